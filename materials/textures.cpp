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

}  // namespace
}  // namespace gt::materials
