#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "materials/colormap.h"
#include "materials/textures.h"

namespace gt::materials {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Rec. 709 / sRGB primaries, D65: relative luminance of linear RGB.
float luminance(const glm::vec3& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// CIE L* from relative luminance (Yn = 1).
double lightness(const glm::vec3& linear) {
  const double y = luminance(linear);
  constexpr double eps = 216.0 / 24389.0;
  constexpr double kappa = 24389.0 / 27.0;
  return y > eps ? 116.0 * std::cbrt(y) - 16.0 : kappa * y;
}

bool finite(const glm::vec3& c) {
  return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b);
}

void expectNear(const glm::vec3& actual, const glm::vec3& expected, float tol,
                const std::string& what) {
  EXPECT_NEAR(actual.r, expected.r, tol) << what;
  EXPECT_NEAR(actual.g, expected.g, tol) << what;
  EXPECT_NEAR(actual.b, expected.b, tol) << what;
}

glm::vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> gauss;
  for (;;) {
    const glm::vec3 v(gauss(rng), gauss(rng), gauss(rng));
    const float len = glm::length(v);
    if (len > 1e-3f) return v / len;
  }
}

// Any unit vector orthogonal to the unit vector v.
glm::vec3 orthogonalTo(const glm::vec3& v) {
  const glm::vec3 axis = std::abs(v.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(v, axis));
}

struct NamedParams {
  const char* name;
  DipoleParams params;
};
const NamedParams kShapes[] = {{"sphere", kSphereDipole}, {"ellipsoid", kEllipsoidDipole}};

// ---------------------------------------------------------------------------------------------
// Dipole texture

TEST(Dipole, BrightPoleAlongDirectionIsTheBrightestSample) {
  std::mt19937 rng(20240517);
  const glm::vec3 bases[] = {{0.5f, 0.5f, 0.5f}, {0.2f, 0.6f, 0.9f}, {0.05f, 0.02f, 0.01f}};
  for (const auto& [shape, params] : kShapes) {
    for (int trial = 0; trial < 8; ++trial) {
      const glm::vec3 v = randomUnit(rng);
      for (const glm::vec3& base : bases) {
        const glm::vec3 pole = dipole(params, v, v, base);
        const float poleLum = luminance(pole);
        for (int i = 0; i < 500; ++i) {
          const glm::vec3 n = randomUnit(rng);
          const glm::vec3 c = dipole(params, n, v, base);
          // The pole saturates (Ka·c + Kd + Ks > 1), so normals close to it can tie; anything
          // that is not saturated must be strictly darker.
          EXPECT_GE(poleLum, luminance(c)) << shape;
          EXPECT_GE(pole.r, c.r) << shape;
          EXPECT_GE(pole.g, c.g) << shape;
          EXPECT_GE(pole.b, c.b) << shape;
          if (c.r < 1.0f || c.g < 1.0f || c.b < 1.0f) {
            EXPECT_GT(poleLum, luminance(c)) << shape;
          }
        }
      }
    }
  }
}

TEST(Dipole, PoleClosedForm) {
  // Small bases keep the pole from saturating in every channel, so the closed form is
  // actually exercised rather than hidden behind the clamp.
  const glm::vec3 bases[] = {{0.0f, 0.0f, 0.0f}, {0.1f, 0.2f, 0.05f}, {0.5f, 0.5f, 0.5f}};
  const glm::vec3 axis(0.0f, 0.0f, 1.0f);  // exactly unit, so v·v = 1 exactly
  const glm::vec3 oblique = glm::normalize(glm::vec3(1.0f, -2.0f, 0.5f));
  for (const auto& [shape, p] : kShapes) {
    for (const glm::vec3& c : bases) {
      const glm::vec3 expected = glm::clamp(p.ka * c + glm::vec3(p.kd + p.ks), 0.0f, 1.0f);
      expectNear(dipole(p, axis, axis, c), expected, 1e-6f, shape);
      // A normalised float vector has v·v = 1 only to an ulp or so, and I_s = (v·v)^s
      // multiplies that error by s: allow s ulps.
      const float tol = p.exponent * 4.0f * std::numeric_limits<float>::epsilon();
      expectNear(dipole(p, oblique, oblique, c), expected, tol, shape);
    }
  }
  const glm::vec3 v = oblique;
  // Unsaturated pole: with these weights the terms must add exactly, not just clamp to 1.
  const DipoleParams soft{10.0f, 0.5f, 0.2f, 0.1f};
  const glm::vec3 c(0.2f, 0.4f, 0.6f);
  expectNear(dipole(soft, v, v, c), soft.ka * c + glm::vec3(0.3f), 1e-6f, "soft");
  // Equator: I_d = I_s = 0, only Ka·c remains.
  expectNear(dipole(soft, orthogonalTo(v), v, c), soft.ka * c, 1e-6f, "soft equator");
  // Dark side, unsaturated: both terms negative, I_s = -|v·n|^s.
  const glm::vec3 n = glm::normalize(-0.5f * v + std::sqrt(0.75f) * orthogonalTo(v));
  const float d = glm::dot(v, n);
  const glm::vec3 dark = soft.ka * c + glm::vec3(soft.kd * d - soft.ks * std::pow(-d, 10.0f));
  expectNear(dipole(soft, n, v, c), glm::clamp(dark, 0.0f, 1.0f), 1e-6f, "soft dark side");
}

TEST(Dipole, DarkPoleIsBlack) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> channel(0.0f, 0.999f);
  for (const auto& [shape, params] : kShapes) {
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 v = randomUnit(rng);
      const glm::vec3 base(channel(rng), channel(rng), channel(rng));
      const glm::vec3 c = dipole(params, -v, v, base);
      EXPECT_EQ(c.r, 0.0f) << shape;
      EXPECT_EQ(c.g, 0.0f) << shape;
      EXPECT_EQ(c.b, 0.0f) << shape;
    }
    const glm::vec3 grey = dipole(params, glm::vec3(0, 0, -1), glm::vec3(0, 0, 1), glm::vec3(0.5f));
    EXPECT_EQ(grey, glm::vec3(0.0f)) << shape;
  }
}

TEST(Dipole, LuminanceMonotoneAlongGreatCircle) {
  std::mt19937 rng(99);
  const glm::vec3 base(0.3f, 0.5f, 0.2f);
  for (const auto& [shape, params] : kShapes) {
    for (int trial = 0; trial < 4; ++trial) {
      const glm::vec3 v = randomUnit(rng);
      const glm::vec3 u = orthogonalTo(v);
      // theta from pi (n = -v) to 0 (n = v): v·n = cos(theta) rises throughout.
      float previous = -1.0f;
      constexpr int kSteps = 2000;
      for (int i = 0; i <= kSteps; ++i) {
        const float theta = 3.14159265f * (1.0f - static_cast<float>(i) / kSteps);
        const glm::vec3 n = std::cos(theta) * v + std::sin(theta) * u;
        const float lum = luminance(dipole(params, n, v, base));
        EXPECT_GE(lum, previous) << shape << " at theta " << theta;
        previous = lum;
      }
      // The sweep actually spans dark to bright, so monotonicity is not vacuous.
      EXPECT_EQ(luminance(dipole(params, -v, v, base)), 0.0f);
      EXPECT_GT(previous, 0.9f);
    }
  }
}

TEST(Dipole, ZeroDirectionGivesBaseColour) {
  const glm::vec3 base(0.3f, 0.6f, 0.9f);
  for (const auto& [shape, params] : kShapes) {
    for (const glm::vec3& n :
         {glm::vec3(0, 0, 1), glm::vec3(0, -1, 0), glm::vec3(-0.6f, 0.8f, 0)}) {
      const glm::vec3 c = dipole(params, n, glm::vec3(0.0f), base);
      EXPECT_TRUE(finite(c)) << shape;
      EXPECT_EQ(c, base) << shape;
    }
    EXPECT_EQ(dipole(params, glm::vec3(0, 0, 1), glm::vec3(0.0f), glm::vec3(1.5f, -0.5f, 0.5f)),
              glm::vec3(1.0f, 0.0f, 0.5f))
        << shape << ": the zero-direction colour is clamped like every other";
  }
}

TEST(Dipole, NaNInputsGiveFiniteColours) {
  const glm::vec3 nanVec(kNaN, kNaN, kNaN);
  const glm::vec3 n(0, 0, 1);
  const glm::vec3 base(0.25f, 0.5f, 0.75f);
  for (const auto& [shape, params] : kShapes) {
    const glm::vec3 a = dipole(params, n, nanVec, base);
    const glm::vec3 b = dipole(params, nanVec, n, base);
    const glm::vec3 c = dipole(params, n, n, nanVec);
    const glm::vec3 d = dipole(params, n, glm::vec3(kNaN, 0, 1), glm::vec3(0.2f, kNaN, 0.4f));
    const glm::vec3 e = dipole(params, nanVec, glm::vec3(0.0f), nanVec);
    for (const glm::vec3& col : {a, b, c, d, e}) {
      EXPECT_TRUE(finite(col)) << shape;
      EXPECT_GE(std::min({col.r, col.g, col.b}), 0.0f) << shape;
      EXPECT_LE(std::max({col.r, col.g, col.b}), 1.0f) << shape;
    }
    EXPECT_EQ(a, base) << shape;
    EXPECT_EQ(b, base) << shape;
  }
}

TEST(Textures, DispatchAndLighting) {
  EXPECT_FALSE(isLit(TextureKind::Flat));
  EXPECT_TRUE(isLit(TextureKind::Diffuse));
  EXPECT_TRUE(isLit(TextureKind::Dipole));

  const glm::vec3 v = glm::normalize(glm::vec3(1, 1, 0));
  const glm::vec3 n = glm::normalize(glm::vec3(1, 0, 1));
  const glm::vec3 base(0.1f, 0.2f, 0.3f);
  // A frame ⟂ v; only the cross texture reads it.
  const glm::vec3 t = glm::normalize(glm::vec3(1, -1, 0)), b = glm::cross(v, t);
  TextureParams sphere, ellipsoid;
  ellipsoid.dipole = kEllipsoidDipole;
  EXPECT_EQ(textureColor(TextureKind::Flat, sphere, n, v, t, b, base), base);
  EXPECT_EQ(textureColor(TextureKind::Diffuse, sphere, n, v, t, b, base), base);
  EXPECT_EQ(textureColor(TextureKind::Dipole, sphere, n, v, t, b, base),
            dipole(kSphereDipole, n, v, base));
  EXPECT_EQ(textureColor(TextureKind::Dipole, ellipsoid, n, v, t, b, base),
            dipole(kEllipsoidDipole, n, v, base));
  EXPECT_NE(textureColor(TextureKind::Dipole, sphere, n, v, t, b, base), base);
}

// ---------------------------------------------------------------------------------------------
// sRGB transfer functions

TEST(Srgb, RoundTrip) {
  constexpr int kSteps = 100000;
  for (int i = 0; i <= kSteps; ++i) {
    const float c = static_cast<float>(i) / kSteps;
    EXPECT_NEAR(linearToSrgb(srgbToLinear(c)), c, 1e-6f) << c;
    EXPECT_NEAR(srgbToLinear(linearToSrgb(c)), c, 1e-6f) << c;
  }
  EXPECT_EQ(srgbToLinear(0.0f), 0.0f);
  EXPECT_NEAR(srgbToLinear(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(linearToSrgb(1.0f), 1.0f, 1e-6f);
  // A reference value: sRGB 0.5 is about 21.4% linear.
  EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-6f);
}

TEST(Srgb, ContinuousAtKnee) {
  constexpr float knee = 0.04045f;
  const float below = srgbToLinear(std::nextafter(knee, 0.0f));
  const float at = srgbToLinear(knee);
  const float above = srgbToLinear(std::nextafter(knee, 1.0f));
  EXPECT_NEAR(at, knee / 12.92f, 1e-9f);
  EXPECT_NEAR(below, at, 1e-8f);
  EXPECT_NEAR(above, at, 1e-8f);
  // Both pieces evaluated at the knee itself agree, not just neighbouring samples.
  EXPECT_NEAR(std::pow((knee + 0.055f) / 1.055f, 2.4f), knee / 12.92f, 1e-8f);

  constexpr float linearKnee = 0.0031308f;
  const float encBelow = linearToSrgb(std::nextafter(linearKnee, 0.0f));
  const float encAbove = linearToSrgb(std::nextafter(linearKnee, 1.0f));
  EXPECT_NEAR(encBelow, encAbove, 1e-7f);
  EXPECT_NEAR(linearToSrgb(linearKnee), knee, 1e-6f);
}

TEST(Srgb, VectorOverloadIsPerChannel) {
  const glm::vec3 c(0.02f, 0.5f, 0.9f);
  EXPECT_EQ(srgbToLinear(c),
            glm::vec3(srgbToLinear(0.02f), srgbToLinear(0.5f), srgbToLinear(0.9f)));
}

// ---------------------------------------------------------------------------------------------
// Colormaps

const std::vector<std::string> kAllNames = {"viridis", "magma",   "inferno",
                                            "plasma",  "cividis", "coolwarm"};
const std::vector<std::string> kUniformNames = {"viridis", "magma", "inferno", "plasma", "cividis"};

TEST(Colormap, NamesInOrder) {
  EXPECT_EQ(Colormap::names(), kAllNames);
}

TEST(Colormap, TablesAreWellFormed) {
  for (const std::string& name : kAllNames) {
    const Colormap& map = Colormap::byName(name);
    EXPECT_EQ(map.name(), name);
    ASSERT_EQ(map.table().size(), 256u) << name;
    for (const glm::vec3& c : map.table()) {
      EXPECT_TRUE(finite(c)) << name;
      EXPECT_GE(std::min({c.r, c.g, c.b}), 0.0f) << name;
      EXPECT_LE(std::max({c.r, c.g, c.b}), 1.0f) << name;
    }
  }
}

TEST(Colormap, ViridisMatchesPublishedValues) {
  // From matplotlib's _cm_listed.py / the BIDS colormap release: if these drift, the
  // generator read the wrong data.
  const Colormap& viridis = Colormap::byName("viridis");
  const glm::vec3 first(0.267004f, 0.004874f, 0.329415f);
  const glm::vec3 last(0.993248f, 0.906157f, 0.143936f);
  expectNear(viridis.table().front(), first, 1e-6f, "viridis table[0]");
  expectNear(viridis.table().back(), last, 1e-6f, "viridis table[255]");
  expectNear(viridis(0.0f), srgbToLinear(first), 1e-6f, "viridis(0)");
  expectNear(viridis(1.0f), srgbToLinear(last), 1e-6f, "viridis(1)");
  // Decoding then re-encoding gives the published numbers back: the map stores nothing lossy.
  const glm::vec3 lin = viridis(1.0f);
  expectNear({linearToSrgb(lin.r), linearToSrgb(lin.g), linearToSrgb(lin.b)}, last, 1e-6f,
             "viridis(1) re-encoded");
}

TEST(Colormap, EndpointsAreFirstAndLastEntriesInLinearLight) {
  for (const std::string& name : kAllNames) {
    const Colormap& map = Colormap::byName(name);
    EXPECT_EQ(map(0.0f), srgbToLinear(map.table().front())) << name;
    EXPECT_EQ(map(1.0f), srgbToLinear(map.table().back())) << name;
    // And every entry sits at i / 255.
    for (std::size_t i = 0; i < map.table().size(); i += 17) {
      expectNear(map(static_cast<float>(i) / 255.0f), srgbToLinear(map.table()[i]), 1e-6f,
                 name + " entry " + std::to_string(i));
    }
  }
}

TEST(Colormap, InterpolatesInLinearLight) {
  for (const std::string& name : kAllNames) {
    const Colormap& map = Colormap::byName(name);
    const auto table = map.table();
    for (std::size_t i : {0u, 40u, 127u, 200u, 254u}) {
      const glm::vec3 a = srgbToLinear(table[i]);
      const glm::vec3 b = srgbToLinear(table[i + 1]);
      const float x = (static_cast<float>(i) + 0.5f) / 255.0f;
      expectNear(map(x), 0.5f * (a + b), 1e-6f, name + " midpoint " + std::to_string(i));
    }
  }
  // The average in linear light differs from the sRGB average where the curve bends: make sure
  // the test above would notice interpolation in the encoded values.
  const auto table = Colormap::byName("viridis").table();
  const glm::vec3 srgbMid = srgbToLinear(0.5f * (table[200] + table[201]));
  const glm::vec3 linMid = 0.5f * (srgbToLinear(table[200]) + srgbToLinear(table[201]));
  EXPECT_GT(glm::length(srgbMid - linMid), 1e-6f);
}

TEST(Colormap, ClampsOutOfRangeAndNaN) {
  for (const std::string& name : kAllNames) {
    const Colormap& map = Colormap::byName(name);
    EXPECT_EQ(map(-0.5f), map(0.0f)) << name;
    EXPECT_EQ(map(-std::numeric_limits<float>::infinity()), map(0.0f)) << name;
    EXPECT_EQ(map(1.5f), map(1.0f)) << name;
    EXPECT_EQ(map(std::numeric_limits<float>::infinity()), map(1.0f)) << name;
    EXPECT_EQ(map(kNaN), map(0.0f)) << name;
    EXPECT_TRUE(finite(map(std::nextafter(1.0f, 0.0f)))) << name;
  }
}

TEST(Colormap, PerceptuallyUniformMapsRiseInLightness) {
  for (const std::string& name : kUniformNames) {
    const Colormap& map = Colormap::byName(name);
    // On the entries themselves...
    double previous = -1.0;
    for (const glm::vec3& c : map.table()) {
      const double l = lightness(srgbToLinear(c));
      EXPECT_GT(l, previous) << name;
      previous = l;
    }
    // ...and between them, through operator().
    previous = -1.0;
    constexpr int kSteps = 4096;
    for (int i = 0; i <= kSteps; ++i) {
      const double l = lightness(map(static_cast<float>(i) / kSteps));
      EXPECT_GT(l, previous) << name << " at " << i;
      previous = l;
    }
  }
}

TEST(Colormap, CoolwarmIsDivergingAroundNeutralGrey) {
  const Colormap& map = Colormap::byName("coolwarm");
  const glm::vec3 cool = map(0.0f);
  const glm::vec3 warm = map(1.0f);
  EXPECT_GT(cool.b, cool.r);
  EXPECT_GT(cool.b, cool.g);
  EXPECT_GT(warm.r, warm.g);
  EXPECT_GT(warm.r, warm.b);
  const glm::vec3 mid = map(0.5f);
  EXPECT_NEAR(mid.r, mid.g, 0.1f);
  EXPECT_NEAR(mid.g, mid.b, 0.1f);
  EXPECT_NEAR(mid.r, mid.b, 0.1f);
  // Diverging: the centre is the lightest point and the ends are comparably dark.
  EXPECT_GT(luminance(mid), luminance(cool));
  EXPECT_GT(luminance(mid), luminance(warm));
  EXPECT_NEAR(lightness(cool), lightness(warm), 10.0);
  // Roughly symmetric lightness about the centre.
  for (float t : {0.1f, 0.25f, 0.4f}) {
    EXPECT_NEAR(lightness(map(0.5f - t)), lightness(map(0.5f + t)), 8.0) << t;
  }
}

TEST(Colormap, UnknownNameThrowsWithAllowedList) {
  try {
    Colormap::byName("jet");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("jet"), std::string::npos) << message;
    for (const std::string& name : kAllNames) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
  EXPECT_THROW(Colormap::byName(""), std::invalid_argument);
  EXPECT_THROW(Colormap::byName("Viridis"), std::invalid_argument);
}

TEST(Colormap, RejectsDegenerateTables) {
  EXPECT_THROW(Colormap("one", {glm::vec3(0.5f)}), std::invalid_argument);
  EXPECT_THROW(Colormap("none", {}), std::invalid_argument);
  const Colormap two("two", {glm::vec3(0.0f), glm::vec3(1.0f)});
  expectNear(two(0.5f), glm::vec3(0.5f), 1e-6f, "two-entry map");
}

}  // namespace
}  // namespace gt::materials

namespace gt::materials {
namespace {

TEST(ColorMapping, MapsTheRangeOntoTheColormapAndClamps) {
  const Colormap& cm = Colormap::byName("viridis");
  ColorMapping m;
  m.colormap = &cm;
  m.lo = 2.0f;
  m.hi = 6.0f;
  EXPECT_EQ(m(2.0f), cm(0.0f));
  EXPECT_EQ(m(6.0f), cm(1.0f));
  EXPECT_EQ(m(4.0f), cm(0.5f));
  EXPECT_EQ(m(-100.0f), cm(0.0f));
  EXPECT_EQ(m(1e30f), cm(1.0f));
  const glm::vec3 nan = m(std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(std::isfinite(nan.r) && std::isfinite(nan.g) && std::isfinite(nan.b));
}

TEST(ColorMapping, ConstantColourIgnoresTheValue) {
  ColorMapping m;
  m.constant = glm::vec3(0.1f, 0.2f, 0.3f);
  EXPECT_EQ(m(0.0f), m.constant);
  EXPECT_EQ(m(1e9f), m.constant);
}

}  // namespace
}  // namespace gt::materials

// ---------------------------------------------------------------------------------------------
// Cross mark and concentric ring textures (§2.2.5, §2.2.6, §5.4.2, §5.4.3)

namespace gt::materials {
namespace {

constexpr float kTestPi = 3.14159265358979323846f;
constexpr float kMargin = 1e-3f;  // radians (or cosine units) kept away from every boundary

// The thesis's triangle colour, written out independently of CrossParams.
glm::vec3 thesisTriangle(const glm::vec3& c) {
  return glm::clamp(c * 0.45f + glm::vec3(1.0f, 1.0f, 1.0f) * 0.65f, 0.0f, 1.0f);
}

// A random right-handed orthonormal frame (v, y, z) built by Gram–Schmidt, independent of
// geometry::frameAround (textures take whatever frame the caller gives).
struct TestFrame {
  glm::vec3 v, y, z;
};
TestFrame randomFrame(std::mt19937& rng) {
  const glm::vec3 v = randomUnit(rng);
  for (;;) {
    const glm::vec3 r = randomUnit(rng);
    const glm::vec3 t = r - glm::dot(r, v) * v;
    if (glm::length(t) < 0.1f) continue;
    const glm::vec3 y = glm::normalize(t);
    return {v, y, glm::cross(v, y)};
  }
}

// The unit normal at polar angle theta from v and azimuth phi from y towards z.
glm::vec3 normalAt(const TestFrame& f, float theta, float phi) {
  return glm::normalize(std::cos(theta) * f.v +
                        std::sin(theta) * (std::cos(phi) * f.y + std::sin(phi) * f.z));
}

// Distance of the azimuth phi to the nearest multiple of π/2, in [0, π/4].
float offAxis(float phi) {
  const float quarter = kTestPi / 2.0f;
  float r = std::fmod(phi, quarter);
  if (r < 0.0f) r += quarter;
  return std::min(r, quarter - r);
}

glm::vec3 cross(const TestFrame& f, const glm::vec3& n, const glm::vec3& base,
                const CrossParams& p = CrossParams{}) {
  return crossMark(p, n, f.v, f.y, f.z, base);
}

TEST(CrossMark, DefaultsAreTheThesisValues) {
  const CrossParams p;
  EXPECT_FLOAT_EQ(p.armAngle, 0.08f * kTestPi);
  EXPECT_FLOAT_EQ(p.armScale, 0.45f);
  EXPECT_EQ(p.armLift, glm::vec3(0.65f));
  EXPECT_FLOAT_EQ(p.spotAngle, 35.0f * kTestPi / 180.0f);
  EXPECT_EQ(p.spotColor, glm::vec3(0.0f));
  EXPECT_TRUE(isLit(TextureKind::Cross));
  EXPECT_TRUE(isLit(TextureKind::Rings));
}

TEST(CrossMark, HeadArmsFollowTheAngleTolerance) {
  std::mt19937 rng(5402);
  std::uniform_real_distribution<float> polar(0.01f, kTestPi / 2.0f - 0.01f);
  std::uniform_real_distribution<float> azimuth(-kTestPi, kTestPi);
  const float eps = CrossParams{}.armAngle;
  const glm::vec3 bases[] = {{0.2f, 0.4f, 0.6f}, {0.9f, 0.95f, 1.0f}, {0.0f, 0.0f, 0.0f}};
  int onArm = 0;
  int offArm = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const TestFrame f = randomFrame(rng);
    for (const glm::vec3& base : bases) {
      for (int i = 0; i < 500; ++i) {
        const float theta = polar(rng);
        const float phi = azimuth(rng);
        const float off = offAxis(phi);
        if (std::abs(off - eps) < kMargin) continue;
        const glm::vec3 n = normalAt(f, theta, phi);
        const glm::vec3 c = cross(f, n, base);
        if (off < eps) {
          ++onArm;
          expectNear(c, thesisTriangle(base), 1e-6f, "on arm");
        } else {
          ++offArm;
          EXPECT_EQ(c, base) << "off arm at theta " << theta << " phi " << phi;
        }
      }
    }
  }
  // Both sides were exercised: the arms cover 4·2θ_ε / 2π = 32% of the azimuths.
  EXPECT_GT(onArm, 5000);
  EXPECT_GT(offArm, 15000);
}

TEST(CrossMark, TriangleColourIsTheClampedThesisBlend) {
  const TestFrame f{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  const glm::vec3 n = normalAt(f, 0.5f, 0.0f);  // on the +y arm
  // Unsaturated, saturating and out-of-range bases.
  EXPECT_EQ(cross(f, n, glm::vec3(0.2f, 0.4f, 0.6f)),
            glm::vec3(0.45f * 0.2f + 0.65f, 0.45f * 0.4f + 0.65f, 0.45f * 0.6f + 0.65f));
  EXPECT_EQ(cross(f, n, glm::vec3(1.0f)), glm::vec3(1.0f));
  EXPECT_EQ(cross(f, n, glm::vec3(-2.0f, 0.0f, 3.0f)), glm::vec3(0.0f, 0.65f, 1.0f));
  // Other weights are honoured.
  CrossParams p;
  p.armScale = 0.5f;
  p.armLift = glm::vec3(0.1f, 0.2f, 0.3f);
  expectNear(cross(f, n, glm::vec3(0.2f), p), glm::vec3(0.2f, 0.3f, 0.4f), 1e-6f, "weights");
}

TEST(CrossMark, TailHasTheSpotAndNoArms) {
  std::mt19937 rng(5422);
  std::uniform_real_distribution<float> azimuth(-kTestPi, kTestPi);
  const float spot = CrossParams{}.spotAngle;
  const glm::vec3 base(0.3f, 0.5f, 0.7f);
  for (int trial = 0; trial < 20; ++trial) {
    const TestFrame f = randomFrame(rng);
    // rho: angle from -v. Inside the spot: black. Outside, on the tail: base, even at the
    // azimuths of the arms (phi = 0, π/2, ...), which belong to the head only.
    std::uniform_real_distribution<float> inside(0.0f, spot - kMargin);
    std::uniform_real_distribution<float> outside(spot + kMargin, kTestPi / 2.0f - kMargin);
    for (int i = 0; i < 300; ++i) {
      const float phi = i % 3 == 0 ? static_cast<float>(i % 4) * kTestPi / 2.0f : azimuth(rng);
      EXPECT_EQ(cross(f, normalAt(f, kTestPi - inside(rng), phi), base), glm::vec3(0.0f));
      EXPECT_EQ(cross(f, normalAt(f, kTestPi - outside(rng), phi), base), base);
    }
    EXPECT_EQ(cross(f, -f.v, base), glm::vec3(0.0f));
    // The equator itself (v·n = 0 up to rounding) is never an arm.
    EXPECT_NE(cross(f, normalAt(f, kTestPi / 2.0f + kMargin, 0.0f), base), thesisTriangle(base));
  }
  // spotAngle = 0 turns the spot off; a coloured spot is honoured.
  const TestFrame f{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  CrossParams p;
  p.spotAngle = 0.0f;
  EXPECT_EQ(cross(f, -f.v, base, p), base);
  p.spotAngle = 0.5f;
  p.spotColor = glm::vec3(0.2f, 0.0f, 0.1f);
  EXPECT_EQ(cross(f, -f.v, base, p), p.spotColor);
  EXPECT_EQ(cross(f, normalAt(f, kTestPi - (0.5f - kMargin), 1.0f), base, p), p.spotColor);
  EXPECT_EQ(cross(f, normalAt(f, kTestPi - (0.5f + kMargin), 1.0f), base, p), base);
}

// Runs of `true` around a circle of samples: (first, last) index of each; `last` runs past
// size() - 1 when a run wraps around through index 0.
std::vector<std::pair<int, int>> circularRuns(const std::vector<bool>& on) {
  const int n = static_cast<int>(on.size());
  if (std::all_of(on.begin(), on.end(), [](bool b) { return b; })) return {{0, n - 1}};
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < n; ++i) {
    if (!on[i] || on[(i + n - 1) % n]) continue;  // not the first sample of a run
    int j = i;
    while (on[(j + 1) % n]) ++j;
    runs.emplace_back(i, j);
  }
  return runs;
}

TEST(CrossMark, FourArmsCentredOnTheAxes) {
  std::mt19937 rng(1234);
  const float eps = CrossParams{}.armAngle;
  const glm::vec3 base(0.2f, 0.4f, 0.6f);
  constexpr int kSteps = 7200;  // 0.05° per step
  const float step = 2.0f * kTestPi / kSteps;
  for (int trial = 0; trial < 6; ++trial) {
    const TestFrame f = randomFrame(rng);
    // At 30° as the brief's circle, and nearer the pole and the equator: the arms have the
    // same angular width everywhere, so they narrow in arc length towards the pole: triangles.
    for (const float polarDeg : {30.0f, 5.0f, 80.0f}) {
      const float theta = polarDeg * kTestPi / 180.0f;
      std::vector<bool> on(kSteps);
      for (int i = 0; i < kSteps; ++i) {
        const glm::vec3 c = cross(f, normalAt(f, theta, static_cast<float>(i) * step), base);
        on[i] = c != base;
        if (on[i]) {
          expectNear(c, thesisTriangle(base), 1e-6f, "arm sample");
        }
      }
      const auto runs = circularRuns(on);
      ASSERT_EQ(runs.size(), 4u) << "at polar angle " << polarDeg;
      std::vector<float> centres;
      for (const auto& [first, last] : runs) {
        const float width = static_cast<float>(last - first + 1) * step;
        EXPECT_NEAR(width, 2.0f * eps, 2.0f * step) << polarDeg;
        float centre = 0.5f * static_cast<float>(first + last) * step;
        if (centre >= 2.0f * kTestPi - 2.0f * step) centre -= 2.0f * kTestPi;
        centres.push_back(centre);
      }
      std::sort(centres.begin(), centres.end());
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(centres[k], static_cast<float>(k) * kTestPi / 2.0f, step)
            << "arm " << k << " at polar angle " << polarDeg;
      }
      // The arm colour is the thesis's.
      expectNear(cross(f, normalAt(f, theta, 0.0f), base), thesisTriangle(base), 1e-6f, "arm");
    }
  }
}

TEST(CrossMark, ArmsFollowTheCallersFrame) {
  std::mt19937 rng(77);
  const glm::vec3 base(0.2f, 0.4f, 0.6f);
  for (int trial = 0; trial < 10; ++trial) {
    const TestFrame f = randomFrame(rng);
    // The same frame turned by 45° about v: its arms lie between the original ones.
    const float h = std::sqrt(0.5f);
    const glm::vec3 y45 = h * (f.y + f.z);
    const glm::vec3 z45 = h * (f.z - f.y);
    const glm::vec3 n = normalAt(f, 0.7f, 0.0f);
    EXPECT_EQ(crossMark(CrossParams{}, n, f.v, f.y, f.z, base), thesisTriangle(base));
    EXPECT_EQ(crossMark(CrossParams{}, n, f.v, y45, z45, base), base);
  }
}

TEST(CrossMark, ZeroDirectionAndNaN) {
  const glm::vec3 nanVec(kNaN, kNaN, kNaN);
  const glm::vec3 base(0.25f, 0.5f, 0.75f);
  const CrossParams p;
  const glm::vec3 y(1, 0, 0), z(0, 1, 0), v(0, 0, 1);
  for (const glm::vec3& n : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0)}) {
    EXPECT_EQ(crossMark(p, n, glm::vec3(0.0f), y, z, base), base);
  }
  EXPECT_EQ(crossMark(p, v, glm::vec3(0.0f), y, z, glm::vec3(1.5f, -0.5f, 0.5f)),
            glm::vec3(1.0f, 0.0f, 0.5f));
  const glm::vec3 onArm = glm::normalize(glm::vec3(1, 0, 1));
  const glm::vec3 results[] = {crossMark(p, nanVec, v, y, z, base),
                               crossMark(p, onArm, nanVec, y, z, base),
                               crossMark(p, onArm, v, nanVec, z, base),
                               crossMark(p, onArm, v, y, nanVec, base),
                               crossMark(p, onArm, v, y, z, nanVec),
                               crossMark(p, -v, v, y, z, nanVec),
                               crossMark(p, nanVec, glm::vec3(0.0f), nanVec, nanVec, nanVec)};
  for (const glm::vec3& c : results) {
    EXPECT_TRUE(finite(c));
    EXPECT_GE(std::min({c.r, c.g, c.b}), 0.0f);
    EXPECT_LE(std::max({c.r, c.g, c.b}), 1.0f);
  }
  EXPECT_EQ(results[0], base);
  EXPECT_EQ(results[1], base);
  EXPECT_EQ(results[2], base);
}

// --- rings

glm::vec3 ringAtCosine(const RingParams& p, const TestFrame& f, float x, float phi,
                       const glm::vec3& base) {
  return concentricRings(p, normalAt(f, std::acos(x), phi), f.v, base);
}

TEST(ConcentricRings, DefaultsAreTheThesisIntervals) {
  const RingParams p;
  ASSERT_EQ(p.count, 3u);
  EXPECT_EQ(p.intervals[0].lo, -0.05f);
  EXPECT_EQ(p.intervals[0].hi, 0.25f);
  EXPECT_EQ(p.intervals[1].lo, 0.63f);
  EXPECT_EQ(p.intervals[1].hi, 0.75f);
  EXPECT_EQ(p.intervals[2].lo, 0.97f);
  EXPECT_EQ(p.intervals[2].hi, std::numeric_limits<float>::infinity());
  EXPECT_EQ(p.color, glm::vec3(0.05f));
}

TEST(ConcentricRings, InsideIntervalsRingOutsideBase) {
  std::mt19937 rng(5430);
  std::uniform_real_distribution<float> azimuth(-kTestPi, kTestPi);
  std::uniform_real_distribution<float> anyX(-1.0f, 1.0f);
  const RingParams p;
  const glm::vec3 base(0.8f, 0.6f, 0.4f);
  int inside = 0;
  int outside = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const TestFrame f = randomFrame(rng);
    for (std::size_t k = 0; k < p.count; ++k) {
      const float hi = std::min(p.intervals[k].hi, 1.0f);
      std::uniform_real_distribution<float> inX(p.intervals[k].lo + kMargin, hi - kMargin);
      for (int i = 0; i < 100; ++i) {
        EXPECT_EQ(ringAtCosine(p, f, inX(rng), azimuth(rng), base), p.color) << "ring " << k;
      }
    }
    for (int i = 0; i < 1000; ++i) {
      const float x = anyX(rng);
      bool near = false;
      bool in = false;
      for (std::size_t k = 0; k < p.count; ++k) {
        near = near || std::abs(x - p.intervals[k].lo) < kMargin ||
               std::abs(x - p.intervals[k].hi) < kMargin;
        in = in || (x > p.intervals[k].lo && x < p.intervals[k].hi);
      }
      if (near) continue;
      (in ? inside : outside)++;
      EXPECT_EQ(ringAtCosine(p, f, x, azimuth(rng), base), in ? p.color : base) << "x " << x;
    }
    // The cap runs right up to the pole.
    EXPECT_EQ(concentricRings(p, f.v, f.v, base), p.color);
    for (float x = 0.97f + kMargin; x < 1.0f; x += 1e-4f) {
      EXPECT_EQ(ringAtCosine(p, f, x, azimuth(rng), base), p.color) << "cap at x " << x;
    }
    // And the tail pole is plain.
    EXPECT_EQ(concentricRings(p, -f.v, f.v, base), base);
  }
  // Rings cover 0.30 + 0.12 + 0.03 of the 2 units of x.
  EXPECT_GT(inside, 3000);
  EXPECT_GT(outside, 12000);
}

TEST(ConcentricRings, GreatCircleShowsTwoRingsAndACapInOrder) {
  std::mt19937 rng(2026);
  const RingParams p;
  const glm::vec3 base(0.8f, 0.6f, 0.4f);
  constexpr int kSteps = 20000;
  const float step = kTestPi / kSteps;
  for (int trial = 0; trial < 6; ++trial) {
    const TestFrame f = randomFrame(rng);
    const float phi = std::uniform_real_distribution<float>(-kTestPi, kTestPi)(rng);
    // theta from π (n = -v) down to 0 (n = +v).
    std::vector<std::pair<float, float>> runs;  // (theta entering, theta leaving)
    bool was = false;
    for (int i = 0; i <= kSteps; ++i) {
      const float theta = kTestPi - static_cast<float>(i) * step;
      const glm::vec3 c = concentricRings(p, normalAt(f, theta, phi), f.v, base);
      const bool ring = c == p.color;
      if (!ring) {
        EXPECT_EQ(c, base);
      }
      if (ring && !was) runs.emplace_back(theta, theta);
      if (ring) runs.back().second = theta;
      was = ring;
    }
    ASSERT_EQ(runs.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(runs[k].first, std::acos(p.intervals[k].lo), step) << "ring " << k << " start";
      const float end = p.intervals[k].hi > 1.0f ? 0.0f : std::acos(p.intervals[k].hi);
      EXPECT_NEAR(runs[k].second, end, step) << "ring " << k << " end";
    }
  }
}

TEST(ConcentricRings, CustomIntervalsCountAndColour) {
  const TestFrame f{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  const glm::vec3 base(0.8f, 0.6f, 0.4f);
  RingParams p;
  p.count = 0;
  for (float x = -1.0f; x <= 1.0f; x += 0.01f) EXPECT_EQ(ringAtCosine(p, f, x, 0.3f, base), base);
  // Every slot filled and count beyond the capacity: clamped, and all kMaxRings read.
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < kMaxRings; ++k) p.intervals[k] = {2.0f, 3.0f};
  p.intervals[kMaxRings - 1] = {-inf, inf};
  p.count = 1000;
  p.color = glm::vec3(1.0f, 0.0f, 0.0f);
  EXPECT_EQ(ringAtCosine(p, f, 0.1f, 0.3f, base), p.color);
  p.count = kMaxRings - 1;
  EXPECT_EQ(ringAtCosine(p, f, 0.1f, 0.3f, base), base);
  // Out-of-range ring colours are clamped.
  p.count = kMaxRings;
  p.color = glm::vec3(2.0f, -1.0f, 0.5f);
  EXPECT_EQ(ringAtCosine(p, f, 0.1f, 0.3f, base), glm::vec3(1.0f, 0.0f, 0.5f));
}

TEST(ConcentricRings, ZeroDirectionAndNaN) {
  const glm::vec3 nanVec(kNaN, kNaN, kNaN);
  const glm::vec3 base(0.25f, 0.5f, 0.75f);
  const RingParams p;
  const glm::vec3 v(0, 0, 1);
  // Zero direction: x = 0 would sit in the equatorial ring; it must not.
  for (const glm::vec3& n : {glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0)}) {
    EXPECT_EQ(concentricRings(p, n, glm::vec3(0.0f), base), base);
  }
  EXPECT_EQ(concentricRings(p, v, glm::vec3(0.0f), glm::vec3(1.5f, -0.5f, 0.5f)),
            glm::vec3(1.0f, 0.0f, 0.5f));
  const glm::vec3 results[] = {concentricRings(p, nanVec, v, base),
                               concentricRings(p, v, nanVec, base),
                               concentricRings(p, glm::vec3(1, 0, 0), v, nanVec),
                               concentricRings(p, nanVec, glm::vec3(0.0f), nanVec)};
  for (const glm::vec3& c : results) {
    EXPECT_TRUE(finite(c));
    EXPECT_GE(std::min({c.r, c.g, c.b}), 0.0f);
    EXPECT_LE(std::max({c.r, c.g, c.b}), 1.0f);
  }
  EXPECT_EQ(results[0], base);
  EXPECT_EQ(results[1], base);
  RingParams nanRing;
  nanRing.color = nanVec;
  EXPECT_TRUE(finite(concentricRings(nanRing, v, v, base)));
}

// --- dispatch

TEST(Textures, DispatchNewKinds) {
  const glm::vec3 v = glm::normalize(glm::vec3(1, 2, -2));
  const glm::vec3 y = glm::normalize(glm::cross(v, glm::vec3(0, 0, 1)));
  const TestFrame f{v, y, glm::cross(v, y)};
  const glm::vec3 base(0.1f, 0.2f, 0.3f);
  // nArm: on the +y arm with x = 0.5 (between the rings); nRing: x = 0.7 (second ring), off the
  // arms. Together they tell every texture apart.
  const glm::vec3 nArm = normalAt(f, std::acos(0.5f), 0.0f);
  const glm::vec3 nRing = normalAt(f, std::acos(0.7f), kTestPi / 4.0f);
  ASSERT_EQ(crossMark(CrossParams{}, nArm, v, f.y, f.z, base), thesisTriangle(base));
  ASSERT_EQ(crossMark(CrossParams{}, nRing, v, f.y, f.z, base), base);
  ASSERT_EQ(concentricRings(RingParams{}, nArm, v, base), base);
  ASSERT_EQ(concentricRings(RingParams{}, nRing, v, base), RingParams{}.color);

  // Every parameter block and the caller's frame reach their texture.
  TextureParams params;
  params.dipole = {5.0f, 0.5f, 0.2f, 0.1f};
  params.cross.armAngle = 0.3f;
  params.cross.armLift = glm::vec3(0.3f);
  params.rings.color = glm::vec3(0.9f, 0.1f, 0.1f);
  const float h = std::sqrt(0.5f);
  const glm::vec3 y45 = h * (f.y + f.z);
  const glm::vec3 z45 = h * (f.z - f.y);
  for (const glm::vec3& n : {nArm, nRing}) {
    EXPECT_EQ(textureColor(TextureKind::Flat, params, n, v, y45, z45, base), base);
    EXPECT_EQ(textureColor(TextureKind::Diffuse, params, n, v, y45, z45, base), base);
    EXPECT_EQ(textureColor(TextureKind::Dipole, params, n, v, y45, z45, base),
              dipole(params.dipole, n, v, base));
    EXPECT_EQ(textureColor(TextureKind::Cross, params, n, v, y45, z45, base),
              crossMark(params.cross, n, v, y45, z45, base));
    EXPECT_EQ(textureColor(TextureKind::Rings, params, n, v, y45, z45, base),
              concentricRings(params.rings, n, v, base));
  }
  // In the turned frame nRing is on an arm and nArm is not.
  EXPECT_EQ(textureColor(TextureKind::Cross, params, nRing, v, y45, z45, base),
            glm::clamp(0.45f * base + glm::vec3(0.3f), 0.0f, 1.0f));
  EXPECT_EQ(textureColor(TextureKind::Cross, params, nArm, v, y45, z45, base), base);
  EXPECT_EQ(textureColor(TextureKind::Rings, params, nRing, v, y45, z45, base), params.rings.color);
  // An out-of-range kind falls back to the base colour.
  const auto bogus = static_cast<TextureKind>(99);
  EXPECT_EQ(textureColor(bogus, params, nArm, v, f.y, f.z, base), base);
}

}  // namespace
}  // namespace gt::materials
