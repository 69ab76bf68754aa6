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
  EXPECT_EQ(textureColor(TextureKind::Flat, kSphereDipole, n, v, base), base);
  EXPECT_EQ(textureColor(TextureKind::Diffuse, kSphereDipole, n, v, base), base);
  EXPECT_EQ(textureColor(TextureKind::Dipole, kSphereDipole, n, v, base),
            dipole(kSphereDipole, n, v, base));
  EXPECT_EQ(textureColor(TextureKind::Dipole, kEllipsoidDipole, n, v, base),
            dipole(kEllipsoidDipole, n, v, base));
  EXPECT_NE(textureColor(TextureKind::Dipole, kSphereDipole, n, v, base), base);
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
