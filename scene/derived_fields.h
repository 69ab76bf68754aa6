// Derived fields of thesis §1.2.4 on a regular grid: the gradient ∇v (the Jacobian), curl
// ∇ × v, divergence ∇ · v, and the gradient of a scalar (∇f, and ∇|v| of the magnitude).
//
// §1.2.4 writes ∇v = ⟨∂v/∂x, ∂v/∂y, ∂v/∂z⟩, a 3 × 3 tensor for a vector field (jacobian()), but
// describes it as a vector ("the direction which the field increases the most, while the
// magnitude describes the rate of increase", displayable "as a regular velocity vector
// volume"). That description fits the gradient of a scalar; for a vector field we take the
// scalar to be the magnitude, so magnitudeGradient() = ∇|v| is the vector to draw as glyphs.
//
// Differences (h = GridGeometry::spacing along the axis, n = dims along it, f_q the sample at
// index q along it):
// | where                 | ∂f/∂x at q                              | exact for     | error |
// |-----------------------|-----------------------------------------|---------------|-------|
// | inside, 0 < q < n − 1 | (f_{q+1} − f_{q−1}) / 2h                | quadratics    | O(h²) |
// | first sample, n >= 3  | (−3 f_0 + 4 f_1 − f_2) / 2h             | quadratics    | O(h²) |
// | last sample, n >= 3   | (3 f_{n−1} − 4 f_{n−2} + f_{n−3}) / 2h  | quadratics    | O(h²) |
// | n = 2 (both samples)  | (f_1 − f_0) / h                         | linear fields | O(h)  |
// | n = 1                 | 0 (a slab: no variation along it)       |               |       |
// §1.2.4 warns that derivatives on the volume's surface are "poorly defined due to boundary
// conditions"; the one-sided stencils above keep the boundary second-order (so a rigid rotation
// has curl 2ω on the surface too) instead of dropping or zeroing the outer layer, and leave it
// to the caller to crop the surface if the simulation's boundary conditions make it unphysical.
//
// Non-finite samples are not worked around: IEEE arithmetic carries a NaN (or the NaN of
// Inf − Inf) from any sample a stencil reads into that derivative, and a point whose own sample
// is non-finite gets NaN in every output component even where its stencils skip it (central
// differences do not read the centre), so holes in the data stay holes. Falling back to
// one-sided differences around holes would silently lower the accuracy there.
//
// Inputs are i-fastest, as GridGeometry; outputs have the same layout and length. Sums run in
// double and are rounded to float once. Spacing components must be non-zero (negative spacing
// is fine: it flips the axis and the derivative with it). A size mismatch or negative dims
// throws std::invalid_argument. z-planes run in parallel (oneTBB), each point written by one
// task, so results do not depend on the thread count. On a 128³ grid, one core, curl takes
// about 0.1 µs and divergence 0.05 µs per point.
//
// Scene keys: the glyphs' vectors can be a derived field, and the derived scalars can drive
// colour or visibility (names as the filter chain spells them):
//
//   [filters]
//   orientation = "curl"   # or "magnitude_gradient"; default "velocity" (the data itself)
//
//   [glyphs]
//   color_by = "divergence"   # "curl" and "gradient" give |∇ × v| and |∇|v||
#pragma once

#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "scene/vector_field.h"

namespace gt::scene {

// §1.2.4's ∇v: column j is ∂v/∂x_j, so J[j][i] = ∂v_i/∂x_j (glm is column-major).
std::vector<glm::mat3> jacobian(const GridGeometry& grid, std::span<const glm::vec3> vectors);

// ∇ × v = (∂v_z/∂y − ∂v_y/∂z, ∂v_x/∂z − ∂v_z/∂x, ∂v_y/∂x − ∂v_x/∂y): vorticity (§1.2.4).
std::vector<glm::vec3> curl(const GridGeometry& grid, std::span<const glm::vec3> vectors);

// ∇ · v = ∂v_x/∂x + ∂v_y/∂y + ∂v_z/∂z: compression and expansion (§1.2.4).
std::vector<float> divergence(const GridGeometry& grid, std::span<const glm::vec3> vectors);

// ∇f of a scalar volume (a reader's components = 1).
std::vector<glm::vec3> gradient(const GridGeometry& grid, std::span<const float> scalars);

// ∇|v|: where the field's strength grows fastest, and how fast (the header's reading of
// §1.2.4's gradient). |v| is taken in double before differencing.
std::vector<glm::vec3> magnitudeGradient(const GridGeometry& grid,
                                         std::span<const glm::vec3> vectors);

}  // namespace gt::scene
