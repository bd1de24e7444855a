#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "core/planning/foothold_qp.hpp"

namespace pronk::planning {
namespace {

FootholdProblem standing() {
  FootholdProblem p;
  const double x[4] = {0.34, 0.34, -0.34, -0.34}, y[4] = {0.27, -0.27, 0.27, -0.27};
  for (int l = 0; l < 4; ++l) {
    p.legs[l].hip_xy = {x[l], y[l]};
    p.legs[l].hip_height = 0.45;
  }
  return p;
}

// Within reach the optimum is the weighted mean of the references (a closed form).
TEST(FootholdQp, InReachItIsTheWeightedMeanOfTheReferences) {
  FootholdProblem p = standing();
  for (auto& l : p.legs) {
    l.v_ref = {0.4, 0.1};
    l.hip_velocity = {0.5, 0.0};
  }
  p.legs[2].previous = Eigen::Vector2d(-0.30, 0.29);
  const FootholdWeights w;
  FootholdOptimizer opt(8, w);
  ASSERT_TRUE(opt.solve(p));
  for (int leg = 0; leg < 4; ++leg) {
    const FootholdReferences r = footholdReferences(p, leg);
    Eigen::Vector2d sum = w.default_foothold * r.default_foothold + w.velocity * r.velocity + w.pendulum * r.pendulum;
    double total = w.default_foothold + w.velocity + w.pendulum;
    if (p.legs[leg].previous) {
      sum += w.previous * *p.legs[leg].previous;
      total += w.previous;
    }
    EXPECT_LT((opt.footholds()[leg] - sum / total).norm(), 1e-9) << leg;
    EXPECT_GT(opt.reachMargin(p, leg, opt.footholds()[leg]), 0.0);
  }
  // Faster than asked: the pendulum term puts the foot further ahead.
  const FootholdReferences r = footholdReferences(p, 0);
  EXPECT_GT(r.pendulum.x(), p.legs[0].hip_xy.x());
  EXPECT_NEAR(r.pendulum.x() - p.legs[0].hip_xy.x(), 0.1 * std::sqrt(0.45 / 9.81), 1e-12);
}

// In steady walking (v_hip = v_ref, the pendulum term at the default) the re-plans converge to the
// fixed point of 4.5 x = D + V + 2 D + ½ x (weights 1 default, 1 velocity, 2 pendulum, ½
// previous). With the default D the hip a fraction f of the stance after touch-down (default_shift
// f T v) and V = H + T v / 2: x = H + (3 f + ½) T v / 4. At f = 0 the foot lands T v / 8 ahead of
// its hip at touch-down, the stance trailing by 3 T v / 8; at f = ½ it is centred under the hip.
TEST(FootholdQp, SteadyWalkingFixedPointFollowsTheFootholdPhase) {
  const double T = 0.25;
  const Eigen::Vector2d v(0.8, 0.2);
  for (const double f : {0.0, 0.25, 0.5}) {
    FootholdProblem p = standing();
    for (auto& l : p.legs) {
      l.v_ref = v;
      l.hip_velocity = v;
      l.stance_duration = T;
      l.default_shift = f * T * v;
    }
    FootholdOptimizer opt;
    for (int k = 0; k < 60; ++k) {
      ASSERT_TRUE(opt.solve(p));
      for (int leg = 0; leg < 4; ++leg) p.legs[leg].previous = opt.footholds()[leg];
    }
    for (int leg = 0; leg < 4; ++leg) {
      const Eigen::Vector2d ahead = opt.footholds()[leg] - p.legs[leg].hip_xy;
      EXPECT_LT((ahead - (3.0 * f + 0.5) / 4.0 * T * v).norm(), 1e-9) << f << ": " << ahead.transpose();
      if (f == 0.5) {
        EXPECT_LT((ahead - T * v / 2.0).norm(), 1e-9);
      }
      // The reach stays about the hip at touch-down, where the swing puts the foot down.
      const FootholdProblem still = standing();
      EXPECT_EQ(opt.reachMargin(p, leg, p.legs[leg].hip_xy), opt.reachMargin(still, leg, still.legs[leg].hip_xy));
    }
  }
}

// A stance offset moves every reference by itself and leaves the reach polygon about the hip.
TEST(FootholdQp, AStanceOffsetMovesTheReferencesNotTheReach) {
  FootholdProblem p = standing();
  for (auto& l : p.legs) {
    l.v_ref = {0.3, 0.0};
    l.hip_velocity = {0.4, 0.05};
  }
  FootholdProblem moved = p;
  for (int leg = 0; leg < 4; ++leg) moved.legs[leg].stance_offset = {leg < 2 ? -0.09 : 0.08, 0.0};
  FootholdOptimizer opt;
  for (int leg = 0; leg < 4; ++leg) {
    const FootholdReferences a = footholdReferences(p, leg), b = footholdReferences(moved, leg);
    const Eigen::Vector2d d = moved.legs[leg].stance_offset;
    EXPECT_LT((b.default_foothold - a.default_foothold - d).norm(), 1e-12);
    EXPECT_LT((b.velocity - a.velocity - d).norm(), 1e-12);
    EXPECT_LT((b.pendulum - a.pendulum - d).norm(), 1e-12);
    for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(-0.4, 0.0)})
      EXPECT_EQ(opt.reachMargin(p, leg, x), opt.reachMargin(moved, leg, x));
  }
  // In reach the footholds move by the offset too (the optimum is the references' mean).
  ASSERT_TRUE(opt.solve(p));
  const std::array<Eigen::Vector2d, 4> before = opt.footholds();
  ASSERT_TRUE(opt.solve(moved));
  for (int leg = 0; leg < 4; ++leg)
    EXPECT_LT((opt.footholds()[leg] - before[leg] - moved.legs[leg].stance_offset).norm(), 1e-9) << leg;
  // An offset past the reach is cut at the reach circle about the hip, not followed.
  moved.legs[0].stance_offset = {-2.0, 0.0};
  ASSERT_TRUE(opt.solve(moved));
  EXPECT_GE(opt.reachMargin(moved, 0, opt.footholds()[0]), -1e-9);
  EXPECT_LT(opt.reachMargin(moved, 0, opt.footholds()[0]), 1e-6);
}

// Asked for far too much: every foothold on or inside its polygon, and it is the point of the
// polygon nearest the unconstrained optimum (the metric is isotropic per leg).
TEST(FootholdQp, BeyondReachGivesTheNearestReachableFoothold) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  FootholdOptimizer opt(8);
  int projected = 0;
  for (int trial = 0; trial < 20; ++trial) {
    FootholdProblem p = standing();
    const Eigen::Vector2d v_ref(4.0 * u(rng), 4.0 * u(rng));  // m/s, and the hips even faster: no leg reaches
    for (auto& l : p.legs) {
      l.v_ref = v_ref;
      l.hip_velocity = 2.0 * v_ref + 0.1 * Eigen::Vector2d(u(rng), u(rng));
    }
    ASSERT_TRUE(opt.solve(p));
    for (int leg = 0; leg < 4; ++leg) {
      const Eigen::Vector2d x = opt.footholds()[leg];
      EXPECT_GE(opt.reachMargin(p, leg, x), -1e-9);
      // The unconstrained optimum, then the nearest point of the polygon to it: on one of its
      // edges, since the optimum lies outside.
      const FootholdReferences r = footholdReferences(p, leg);
      const Eigen::Vector2d free = (r.default_foothold + r.velocity + 2.0 * r.pendulum) / 4.0;
      if (opt.reachMargin(p, leg, free) >= 0.0) {  // reachable after all: nothing to project
        EXPECT_LT((x - free).norm(), 1e-9);
        continue;
      }
      ++projected;
      const double R = FootholdOptimizer::reachRadius(p, leg);
      double best = 1e9;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector2d a =
            p.legs[leg].hip_xy + R * Eigen::Vector2d(std::cos(2 * M_PI * k / 8), std::sin(2 * M_PI * k / 8));
        const Eigen::Vector2d b = p.legs[leg].hip_xy + R * Eigen::Vector2d(std::cos(2 * M_PI * (k + 1) / 8),
                                                                           std::sin(2 * M_PI * (k + 1) / 8));
        const double t = std::clamp((free - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * (b - a) - free).norm());
      }
      EXPECT_NEAR((x - free).norm(), best, 1e-7) << "trial " << trial << " leg " << leg;
    }
  }
  EXPECT_GT(projected, 40);
}

TEST(FootholdQp, ReachRadiusFollowsLegLength) {
  FootholdProblem p = standing();
  p.max_leg_length = 0.58;
  p.legs[0].hip_height = 0.45;
  EXPECT_NEAR(FootholdOptimizer::reachRadius(p, 0), std::sqrt(0.58 * 0.58 - 0.45 * 0.45), 1e-12);
  p.legs[0].hip_height = 0.7;  // taller than the leg: a stretched leg reaches only just below
  EXPECT_DOUBLE_EQ(FootholdOptimizer::reachRadius(p, 0), 0.01);
  EXPECT_THROW(FootholdOptimizer(2), std::invalid_argument);
}

}  // namespace
}  // namespace pronk::planning
