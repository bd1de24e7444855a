// estimation::SlipDetector on feet moved by hand: when a loaded stance foot's velocity along the
// ground (a tilted ground too) makes a slide, what is not one (along the normal, a swing foot, a
// speed too short), and the friction factor's hold and linear return.
#include <gtest/gtest.h>

#include <cmath>

#include "core/estimation/slip_detector.hpp"

namespace pronk::estimation {
namespace {

constexpr double kDt = 0.001;

struct Feet {
  std::array<bool, model::kLegs> stance{true, true, true, true};
  std::array<Eigen::Vector3d, model::kLegs> v = model::zeroPerLeg();
};

// Ticks until the detector says foot 0 slips, or -1 within n ticks.
int ticksToSlip(SlipDetector& d, const Feet& feet, const Eigen::Vector3d& n, int ticks) {
  for (int k = 1; k <= ticks; ++k) {
    d.update(kDt, n, feet.stance, feet.v);
    if (d.slipping(0)) return k;
  }
  return -1;
}

TEST(SlipDetector, ALoadedFootMovingAlongTheGroundSlidesOnceTheSpeedHasLasted) {
  SlipOptions o;
  o.friction_scale = 0.5;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const int confirm = static_cast<int>(std::round(o.confirm / kDt));
  Feet feet;
  feet.v[0] = Eigen::Vector3d(1.5 * o.speed, 0.0, 0.0);
  SlipDetector d(o);
  EXPECT_EQ(ticksToSlip(d, feet, up, 50), confirm);
  EXPECT_EQ(d.slips(), 1);
  EXPECT_DOUBLE_EQ(d.frictionScale(0), o.friction_scale);
  for (int f = 1; f < 4; ++f) {
    EXPECT_FALSE(d.slipping(f));
    EXPECT_DOUBLE_EQ(d.frictionScale(f), 1.0) << "only the foot that slid";
  }
  // Sliding on: the same slide, not a new one; stopped and sliding again: a second.
  ticksToSlip(d, feet, up, 20);
  EXPECT_EQ(d.slips(), 1);
  feet.v[0].setZero();
  d.update(kDt, up, feet.stance, feet.v);
  EXPECT_FALSE(d.slipping(0));
  feet.v[0] = Eigen::Vector3d(0.0, -1.5 * o.speed, 0.0);
  EXPECT_EQ(ticksToSlip(d, feet, up, 50), confirm);
  EXPECT_EQ(d.slips(), 2);
}

TEST(SlipDetector, NoSlideAlongTheNormalInTheAirOrForTooShort) {
  SlipOptions o;
  const double tilt = 0.3;
  const Eigen::Vector3d n(-std::sin(tilt), 0.0, std::cos(tilt));
  Feet feet;
  SlipDetector d(o);
  // Fast along the tilted ground's normal (pressed in): no slide; along it, a slide.
  feet.v[0] = 3.0 * o.speed * n;
  EXPECT_EQ(ticksToSlip(d, feet, n, 100), -1);
  feet.v[0] = 1.2 * o.speed * Eigen::Vector3d(std::cos(tilt), 0.0, std::sin(tilt));
  EXPECT_GT(ticksToSlip(d, feet, n, 100), 0);
  // Below the speed, or a swing foot: never.
  d.reset();
  feet.v[0] = Eigen::Vector3d(0.9 * o.speed, 0.0, 0.0);
  EXPECT_EQ(ticksToSlip(d, feet, Eigen::Vector3d::UnitZ(), 100), -1);
  feet.v[0] = Eigen::Vector3d(3.0 * o.speed, 0.0, 0.0);
  feet.stance[0] = false;
  EXPECT_EQ(ticksToSlip(d, feet, Eigen::Vector3d::UnitZ(), 100), -1);
  // Fast for one tick less than the confirmation, then still: never.
  feet.stance[0] = true;
  const int confirm = static_cast<int>(std::round(o.confirm / kDt));
  for (int round = 0; round < 5; ++round) {
    feet.v[0] = Eigen::Vector3d(3.0 * o.speed, 0.0, 0.0);
    EXPECT_EQ(ticksToSlip(d, feet, Eigen::Vector3d::UnitZ(), confirm - 1), -1);
    feet.v[0].setZero();
    d.update(kDt, Eigen::Vector3d::UnitZ(), feet.stance, feet.v);
  }
  EXPECT_EQ(d.slips(), 0);
  EXPECT_DOUBLE_EQ(d.frictionScale(0), 1.0);
}

// After the foot's last slide its factor stays at friction_scale for `hold`, then returns to 1
// along a line over `recover`: at a quarter of the way, 1/4 back.
TEST(SlipDetector, TheFrictionFactorHoldsThenReturnsLinearly) {
  SlipOptions o;
  o.friction_scale = 0.5;
  o.hold = 0.5;
  o.recover = 0.4;
  Feet feet;
  feet.v[0] = Eigen::Vector3d(2.0 * o.speed, 0.0, 0.0);
  SlipDetector d(o);
  ASSERT_GT(ticksToSlip(d, feet, Eigen::Vector3d::UnitZ(), 50), 0);
  feet.v[0].setZero();
  auto run = [&](double seconds) {
    for (int k = 0, n = static_cast<int>(std::round(seconds / kDt)); k < n; ++k)
      d.update(kDt, Eigen::Vector3d::UnitZ(), feet.stance, feet.v);
  };
  run(o.hold - 0.01);
  EXPECT_DOUBLE_EQ(d.frictionScale(0), o.friction_scale);
  run(0.01 + 0.25 * o.recover);
  EXPECT_NEAR(d.frictionScale(0), o.friction_scale + 0.25 * (1.0 - o.friction_scale), 2e-3);
  run(0.75 * o.recover + 0.01);
  EXPECT_DOUBLE_EQ(d.frictionScale(0), 1.0);
}

}  // namespace
}  // namespace pronk::estimation
