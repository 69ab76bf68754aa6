// quake: the full displacement and velocity field of a double-couple point source in a
// homogeneous, isotropic whole space (Aki & Richards, Quantitative Seismology, 2nd ed.,
// eq. 4.29 for a general moment tensor, which for a double couple is eq. 4.32): the
// near-field term (1/r^4), the intermediate-field P and S terms (1/r^2) and the far-field P and
// S terms (1/r), each with its radiation pattern.
//
// Coordinates are the scene's: x east, y north, z up, metres; time in seconds.
//
// The keys and defaults: docs/scene-format.md, [data] with source = "quake" (generated from the
// schema); an example scene: docs/data-sources.md.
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
  double moment(double t) const;                // S(t), rises from 0 to 1
  double rate(double t) const;                  // dS/dt
  double rateDerivative(double t) const;        // d²S/dt²
  double rateSecondDerivative(double t) const;  // d³S/dt³
  double integral(double t) const;              // F(t) with F' = S
  double integral2(double t) const;             // K(t) with K' = F
  double onset() const;  // Gaussian: centre of the moment-rate pulse; Brune: 0, where it starts
 private:
  friend class QuakeSource;

  // Everything the field needs at one instant, from one exp and one erfc (per-point cost).
  // Past the split time (late), S, F and K are also given as the exact ramp of a finished source
  // (S = 1, F = t - c, K = a quadratic) plus tails that decay to zero; differences of F and K at
  // late times are then taken between the tails, not between large, nearly equal values.
  // Real is double, or long double where double overflows (QuakeSource::field).
  template <class Real>
  struct Values {
    Real moment = 0, rate = 0, rateDerivative = 0, rateSecondDerivative = 0, integral = 0,
         integral2 = 0;
    bool late = false;
    Real tailMoment = 0, tailIntegral = 0;
    Real tailIntegral2 = 0;  // up to a constant, which cancels in the field's differences
  };
  template <class Real>
  Values<Real> evaluate(Real t) const;

  SourceTimeFunction kind_;
  double duration_;
  double onset_;
  double split_;  // from here on Values::late holds (see quake_source.cpp)
};

class QuakeSource final : public DataSource {
 public:
  // Timestep k is at time timeStart + k * timeStep (data.time_start, data.time_step).
  explicit QuakeSource(const QuakeSettings& settings, double timeStart = 0.0,
                       double timeStep = kQuakeTimeStep);

  std::optional<std::size_t> timestepCount() const override { return std::nullopt; }
  VectorField timestep(std::int64_t k) const override;
  VectorField sample(double time) const override;  // the velocity field

  // The field at one point; x in metres.
  glm::dvec3 displacement(const glm::dvec3& x, double time) const;
  glm::dvec3 velocity(const glm::dvec3& x, double time) const;
  glm::dvec3 acceleration(const glm::dvec3& x, double time) const;

  // Unit moment tensor (M / M0) in scene coordinates.
  const glm::dmat3& momentTensor() const { return unitMoment_; }
  glm::dvec3 sourcePosition() const { return source_; }
  GridGeometry grid() const;

  // The basin model's S speed at x (m/s); meaningful when settings.basin.enabled.
  double basinVs(const glm::dvec3& x) const;

  // Within this distance of the source the field is evaluated on the sphere of this radius
  // (same direction): the point source is singular at r = 0. At r = 0 exactly it is zero.
  double regularisationRadius() const { return rMin_; }

 private:
  // In double; a point whose double evaluation overflows (only for extreme parameters) is
  // evaluated again in long double, whose range holds every intermediate of double inputs.
  template <int Derivative>
  glm::dvec3 field(const glm::dvec3& x, double time) const;
  template <int Derivative, class Real>
  glm::vec<3, Real> fieldIn(const glm::dvec3& x, double time) const;

  QuakeSettings settings_;
  SourceTimeFunction1D stf_;
  glm::dmat3 unitMoment_{0.0};
  glm::dvec3 source_{0.0};
  double rMin_ = 0.0;
  double timeStart_ = 0.0;
  double timeStep_ = kQuakeTimeStep;
};

}  // namespace gt::scene
