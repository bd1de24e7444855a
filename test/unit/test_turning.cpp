#include "core/planning/turning.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace pronk::planning {
namespace {

// ∫₀ᵗ R(ωs) v ds by composite Simpson's rule: independent of the closed form.
Eigen::Vector2d simpson(const Eigen::Vector2d& v, double w, double t, int n = 2000) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  const double h = t / n;
  for (int i = 0; i <= n; ++i) {
    const double c = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += c * (Eigen::Rotation2Dd(w * i * h) * v);
  }
  return sum * h / 3.0;
}

TEST(Turning, ArcDisplacementIsTheIntegralOfTheTurningVelocity) {
  const Eigen::Vector2d v(1.0, -0.3);
  for (double w : {-2.0, -1.0, -1e-3, -1e-5, 0.0, 1e-6, 2e-5, 0.4, 1.0, 3.0})
    for (double t : {0.0, 0.05, 0.5, 1.3})
      EXPECT_LT((arcDisplacement(v, w, t) - simpson(v, w, t)).norm(), 1e-12) << "ω " << w << " t " << t;
}

TEST(Turning, ItLosesNoDigitsAsTheTurnVanishes) {
  // Small turns against the series v t + (ω t²/2) J v − (ω² t³/6) v, to the round-off of the
  // result: a 1 − cos(ωt) that cancelled would lose the sideways part altogether (9e-14 m at
  // ω = 1e-12, where 1 − cos(5e-13) is 0 in doubles).
  const Eigen::Vector2d v(0.7, 0.2), Jv(-0.2, 0.7);
  const double t = 0.5;
  EXPECT_EQ(arcDisplacement(v, 0.0, t), Eigen::Vector2d(v * t));
  for (double w : {1e-300, 1e-12, -1e-9, 1e-6, -1e-5}) {
    const Eigen::Vector2d series = v * t + 0.5 * w * t * t * Jv - w * w * t * t * t / 6.0 * v;
    EXPECT_LT((arcDisplacement(v, w, t) - series).norm(), 2e-16 * (v * t).norm()) << w;
  }
}

TEST(Turning, AtOneMetrePerSecondAndOneRadianPerSecondItIsTheCircle) {
  // A 1 m circle: after a quarter turn the robot is 1 m ahead and 1 m to the left.
  const Eigen::Vector2d d = arcDisplacement({1.0, 0.0}, 1.0, M_PI / 2);
  EXPECT_NEAR(d.x(), 1.0, 1e-12);
  EXPECT_NEAR(d.y(), 1.0, 1e-12);
  // What the regularizer used to take as the end, x0 + R(ωτ) τ v, is 12.4 cm off at τ = 0.5 s.
  const Eigen::Vector2d rotated_chord = Eigen::Rotation2Dd(0.5) * Eigen::Vector2d(0.5, 0.0);
  EXPECT_NEAR((arcDisplacement({1.0, 0.0}, 1.0, 0.5) - rotated_chord).norm(), 0.124, 1e-3);
}

}  // namespace
}  // namespace pronk::planning
