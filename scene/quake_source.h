// quake: the full displacement and velocity field of a double-couple point source in a
// homogeneous, isotropic whole space (Aki & Richards, Quantitative Seismology, 2nd ed.,
// eq. 4.29 for a general moment tensor, which for a double couple is eq. 4.32): the
// near-field term (1/r^4), the intermediate-field P and S terms (1/r^2) and the far-field P and
// S terms (1/r), each with its radiation pattern.
//
// Coordinates are the scene's: x east, y north, z up, metres; time in seconds.
//
// | parameter        | default              | meaning                                        |
// |------------------|----------------------|------------------------------------------------|
// | dims             | [56, 34, 24]         | grid points (thesis §6.1)                      |
// | spacing          | [100, 100, 100]      | metres between grid points                     |
// | origin           | [0, 0, 0]            | position of grid point (0, 0, 0)               |
// | vp, vs           | 6000, 3464           | P and S speeds, m/s                            |
// | density          | 2700                 | kg/m^3                                         |
// | moment           | 1e15                 | scalar moment M0, N·m                          |
// | stf              | "gaussian"           | "gaussian" (moment rate is a Gaussian) or "brune" |
// | duration         | 0.05                 | Gaussian half-width h / Brune corner time tau  |
// | strike, dip, rake| 30, 60, 90           | degrees, Aki & Richards conventions            |
// | source_position  | grid centre          | hypocentre, metres                             |
//
//   [data]
//   source = "quake"
//   time = 0.35
//   strike = 30
//   dip = 60
//   rake = 90
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

// The moment history M(t)/M0 and what the field needs of it: its first two derivatives and
// its first two antiderivatives (the near-field term integrates over the lag between P and S).
class SourceTimeFunction1D {
 public:
  SourceTimeFunction1D(SourceTimeFunction kind, double duration);
  double moment(double t) const;        // S(t), rises from 0 to 1
  double rate(double t) const;          // dS/dt
  double rateDerivative(double t) const;  // d²S/dt²
  double integral(double t) const;      // F(t) with F' = S
  double integral2(double t) const;     // K(t) with K' = F
  double onset() const;                 // time of the moment-rate peak's centre
 private:
  SourceTimeFunction kind_;
  double duration_;
  double onset_;
};

class QuakeSource final : public DataSource {
 public:
  explicit QuakeSource(const QuakeSettings& settings);

  VectorField sample(double time) const override;

  // The field at one point; x in metres.
  glm::dvec3 displacement(const glm::dvec3& x, double time) const;
  glm::dvec3 velocity(const glm::dvec3& x, double time) const;

  // Unit moment tensor (M / M0) in scene coordinates.
  const glm::dmat3& momentTensor() const { return unitMoment_; }
  glm::dvec3 sourcePosition() const { return source_; }
  GridGeometry grid() const;

  // Within this distance of the source the field is evaluated on the sphere of this radius
  // (same direction): the point source is singular at r = 0. At r = 0 exactly it is zero.
  double regularisationRadius() const { return rMin_; }

 private:
  template <int Derivative>
  glm::dvec3 field(const glm::dvec3& x, double time) const;

  QuakeSettings settings_;
  SourceTimeFunction1D stf_;
  glm::dmat3 unitMoment_{0.0};
  glm::dvec3 source_{0.0};
  double rMin_ = 0.0;
};

}  // namespace gt::scene
