// The textures are defined inline in textures.h (they run per shaded sample). What lives here
// are compile-time checks that the thesis weights give the looks textures.h promises.
#include "materials/textures.h"

namespace gt::materials {
namespace {

// At n = -v the dipole is Ka·c - Kd - Ks, which is black for every base colour c <= 1 exactly
// when Kd + Ks >= Ka.
constexpr bool darkPoleIsBlack(const DipoleParams& p) {
  return p.kd + p.ks >= p.ka;
}
static_assert(darkPoleIsBlack(kSphereDipole), "sphere dipole's dark pole would show colour");
static_assert(darkPoleIsBlack(kEllipsoidDipole), "ellipsoid dipole's dark pole would show colour");

// §5.4.2's triangle colour clamp(0.45·c + 0.65) is never darker than the base colour c for any
// c in [0, 1] (it is a lightening, as the thesis intends after pure white proved too bright)
// exactly when the lift covers the rest of the scale at c = 1: armScale + armLift >= 1.
// (.x/.y/.z: the union members glm initialises, the only ones a constant expression may read.)
constexpr bool armsLighten(const CrossParams& p) {
  return p.armScale + p.armLift.x >= 1.0f && p.armScale + p.armLift.y >= 1.0f &&
         p.armScale + p.armLift.z >= 1.0f && p.armScale <= 1.0f;
}
static_assert(armsLighten(CrossParams{}), "cross arms would darken some base colours");
// The four arms stay separate (they merge at θ_ε >= π/4) and the spot stays on the tail.
static_assert(CrossParams{}.armAngle > 0.0f && CrossParams{}.armAngle < kPi / 4.0f);
static_assert(CrossParams{}.spotAngle > 0.0f && CrossParams{}.spotAngle < kPi / 2.0f);

// §5.4.3's intervals are sorted and disjoint, so the rings are separate bands; the cap reaches
// the pole (x = 1).
constexpr bool ringsSortedAndDisjoint(const RingParams& p) {
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!(p.intervals[i].lo < p.intervals[i].hi)) return false;
    if (i > 0 && !(p.intervals[i - 1].hi < p.intervals[i].lo)) return false;
  }
  return true;
}
static_assert(RingParams{}.count <= kMaxRings);
static_assert(ringsSortedAndDisjoint(RingParams{}), "thesis rings overlap");
static_assert(RingParams{}.intervals[RingParams{}.count - 1].hi > 1.0f, "the cap misses the pole");

}  // namespace
}  // namespace gt::materials
