// Camera paths (scene/camera_path.h): keyframed paths pass through their keys and are smooth
// between them; an orbit is a rotation that closes after a full turn; [animation] maps frames
// to camera and data time linearly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "scene/camera_path.h"
#include "scene/scene_parser.h"

namespace gt::scene {
namespace {

glm::dvec3 randomVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// Keys at uneven times with random positions, targets, ups and fields of view.
CameraSettings randomPath(std::mt19937& rng, int keys) {
  CameraSettings c;
  std::uniform_real_distribution<double> gap(0.1, 3.0);
  std::uniform_real_distribution<double> fov(10.0, 120.0);
  double t = gap(rng);
  for (int i = 0; i < keys; ++i) {
    CameraKeyframe k;
    k.time = t;
    k.position = randomVec(rng, 10.0);
    k.lookAt = randomVec(rng, 1.0);
    k.up = glm::dvec3(0.0, 0.0, 1.0) + randomVec(rng, 0.3);
    if (i % 2 == 0) k.fov = fov(rng);
    c.keyframes.push_back(k);
    t += gap(rng);
  }
  return c;
}

TEST(CameraPath, PassesThroughEveryKey) {
  std::mt19937 rng(19);
  for (int trial = 0; trial < 50; ++trial) {
    const CameraSettings c = randomPath(rng, 2 + trial % 6);
    for (const CameraKeyframe& k : c.keyframes) {
      const CameraSettings at = cameraAt(c, k.time);
      EXPECT_LT(glm::length(*at.position - k.position), 1e-9);
      EXPECT_LT(glm::length(*at.lookAt - k.lookAt), 1e-9);
      EXPECT_LT(glm::length(at.up - k.up), 1e-9);
      EXPECT_NEAR(at.fov, k.fov.value_or(c.fov), 1e-9);
      EXPECT_TRUE(at.keyframes.empty()) << "the result is a still camera";
    }
    // Outside the keys, the end keys hold.
    EXPECT_LT(glm::length(*cameraAt(c, 0.0).position - c.keyframes.front().position), 1e-12);
    EXPECT_LT(glm::length(*cameraAt(c, 1e6).position - c.keyframes.back().position), 1e-12);
  }
}

// C1: the velocity just before a key equals the one just after (a kink would jerk the movie),
// and the path moves continuously within a segment.
TEST(CameraPath, IsSmoothAcrossKeys) {
  std::mt19937 rng(7);
  constexpr double h = 1e-7;  // one-sided differences: error h · acceleration
  for (int trial = 0; trial < 20; ++trial) {
    const CameraSettings c = randomPath(rng, 4);
    for (std::size_t i = 1; i + 1 < c.keyframes.size(); ++i) {
      const double t = c.keyframes[i].time;
      const glm::dvec3 p = *cameraAt(c, t).position;
      const glm::dvec3 before = (p - *cameraAt(c, t - h).position) / h;
      const glm::dvec3 after = (*cameraAt(c, t + h).position - p) / h;
      EXPECT_LT(glm::length(before - after), 1e-3 * (1.0 + glm::length(before)));
      // Catmull-Rom's tangent: the chord of the neighbours over their time.
      const glm::dvec3 chord = (c.keyframes[i + 1].position - c.keyframes[i - 1].position) /
                               (c.keyframes[i + 1].time - c.keyframes[i - 1].time);
      EXPECT_LT(glm::length(after - chord), 1e-3 * (1.0 + glm::length(chord)));
    }
  }
}

TEST(CameraPath, FovStaysBetweenItsKeys) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraSettings c = randomPath(rng, 5);
    for (std::size_t i = 0; i + 1 < c.keyframes.size(); ++i) {
      const double a = c.keyframes[i].fov.value_or(c.fov);
      const double b = c.keyframes[i + 1].fov.value_or(c.fov);
      for (double s = 0.0; s <= 1.0; s += 0.125) {
        const double t = c.keyframes[i].time + s * (c.keyframes[i + 1].time - c.keyframes[i].time);
        const double fov = cameraAt(c, t).fov;
        EXPECT_GE(fov, std::min(a, b) - 1e-12);
        EXPECT_LE(fov, std::max(a, b) + 1e-12);
      }
    }
  }
}

TEST(CameraOrbit, ReturnsToItsStartAfterAFullTurn) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> rate(-90.0, 90.0);
  for (int trial = 0; trial < 50; ++trial) {
    CameraSettings c;
    c.position = randomVec(rng, 10.0);
    c.lookAt = randomVec(rng, 1.0);
    c.orbit.enabled = true;
    c.orbit.axis = randomVec(rng, 1.0);
    c.orbit.center = randomVec(rng, 2.0);
    c.orbit.degreesPerSecond = rate(rng);
    if (std::abs(c.orbit.degreesPerSecond) < 1.0) continue;
    const double turn = 360.0 / std::abs(c.orbit.degreesPerSecond);
    const CameraSettings start = cameraAt(c, 0.0);
    const CameraSettings full = cameraAt(c, turn);
    const CameraSettings half = cameraAt(c, turn / 2);
    EXPECT_LT(glm::length(*full.position - *start.position), 1e-9);
    EXPECT_LT(glm::length(*full.lookAt - *start.lookAt), 1e-9);
    EXPECT_LT(glm::length(full.up - start.up), 1e-9);
    // A rotation: the distance to the axis and the height along it are kept; half a turn puts
    // the eye on the far side of the axis.
    const glm::dvec3 axis = glm::normalize(c.orbit.axis);
    const auto radial = [&](const glm::dvec3& p) {
      const glm::dvec3 d = p - *c.orbit.center;
      return d - axis * glm::dot(d, axis);
    };
    EXPECT_NEAR(glm::length(radial(*half.position)), glm::length(radial(*c.position)), 1e-9);
    EXPECT_NEAR(glm::dot(*half.position - *c.orbit.center, axis),
                glm::dot(*c.position - *c.orbit.center, axis), 1e-9);
    EXPECT_LT(glm::length(radial(*half.position) + radial(*c.position)), 1e-9);
  }
}

TEST(CameraOrbit, TurnsAboutLookAtByDefaultAndNeedsAResolvedCamera) {
  CameraSettings c;
  c.position = glm::dvec3(2.0, 0.0, 1.0);
  c.lookAt = glm::dvec3(1.0, 0.0, 0.0);
  c.orbit.enabled = true;
  c.orbit.degreesPerSecond = 90.0;
  const CameraSettings q = cameraAt(c, 1.0);  // a quarter turn about +z through look_at
  EXPECT_LT(glm::length(*q.position - glm::dvec3(1.0, 1.0, 1.0)), 1e-12);
  EXPECT_LT(glm::length(*q.lookAt - *c.lookAt), 1e-12);
  c.position.reset();
  EXPECT_THROW(cameraAt(c, 1.0), std::logic_error);
}

TEST(Animation, MapsFramesToCameraAndDataTime) {
  AnimationSettings a;
  a.fps = 25.0;
  EXPECT_EQ(animationTime(a, 7).timestep, std::optional<std::int64_t>(7));
  EXPECT_FALSE(animationTime(a, 7).data);
  EXPECT_DOUBLE_EQ(animationTime(a, 50).camera, 2.0);
  EXPECT_FALSE(animationFrameCount(a));
  a.duration = 4.0;
  a.dataTime = glm::dvec2(1.0, 3.0);
  EXPECT_EQ(animationFrameCount(a), std::optional<std::int64_t>(100));
  for (std::int64_t k = 0; k <= 100; k += 5) {
    const AnimationTime at = animationTime(a, k);
    EXPECT_FALSE(at.timestep);
    EXPECT_NEAR(*at.data, 1.0 + 2.0 * static_cast<double>(k) / 100.0, 1e-12);
  }
}

TEST(CameraPath, TheParserChecksKeys) {
  const auto errorOf = [](const std::string& text) {
    try {
      parseScene(text, "t.toml");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string key = "position = [1, 0, 0]\nlook_at = [0, 0, 0]\n";
  EXPECT_NE(
      errorOf("[[camera.keyframe]]\ntime = 1\n" + key + "[[camera.keyframe]]\ntime = 1\n" + key)
          .find("not later than the key before"),
      std::string::npos);
  EXPECT_NE(errorOf("[[camera.keyframe]]\nposition = [1, 0, 0]\nlook_at = [0, 0, 0]\n")
                .find("time: missing"),
            std::string::npos);
  EXPECT_NE(errorOf("[[camera.keyframe]]\ntime = 0\n" + key + "up = [1, 0, 0]\n").find("parallel"),
            std::string::npos);
  EXPECT_NE(errorOf("[animation]\ndata_time = [0, 1]\n").find("no duration"), std::string::npos);
  EXPECT_NE(errorOf("[camera.orbit]\naxis = [0, 0, 0]\n").find("the axis is zero"),
            std::string::npos);
  const Scene s = parseScene("[[camera.keyframe]]\ntime = 0\n" + key + "[[camera.keyframe]]\n" +
                                 "time = 2\nposition = [0, 1, 0]\nlook_at = [0, 0, 0]\n",
                             "t.toml");
  ASSERT_EQ(s.camera.keyframes.size(), 2u);
  EXPECT_TRUE(parseScene(toToml(s), "w.toml").camera == s.camera) << "keys survive toToml";
}

}  // namespace
}  // namespace gt::scene
