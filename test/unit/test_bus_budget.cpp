#include <gtest/gtest.h>

#include "core/model/robot_config.hpp"
#include "core/runtime/bus_load.hpp"
#include "firmware_if/bus_budget.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::can {
namespace {

// 8 data bytes, 11-bit id: 34 + 64 + 13 + ⌊97/4⌋ = 135. 0 bytes: 34 + 13 + 8 = 55 (47 bits of
// frame plus the worst 8 stuff bits). 29-bit id, 8 bytes: 54 + 64 + 13 + 29 = 160.
TEST(BusBudget, WorstCaseFrameLengths) {
  EXPECT_EQ(worstCaseFrameBits(8), 135);
  EXPECT_EQ(worstCaseFrameBits(6), 34 + 48 + 13 + 20);
  EXPECT_EQ(worstCaseFrameBits(0), 55);
  EXPECT_EQ(worstCaseFrameBits(8, true), 160);
}

TEST(BusBudget, DefaultMotorMapCarriesOneKilohertz) {
  for (const char* name : {"a30", "m9"}) {
    const auto robot = model::loadRobot(test::robotConfigPath(name));
    std::vector<int> buses;
    for (const auto& m : robot.config.motors) buses.push_back(m.bus);
    const BudgetResult r = checkBudget(motorTraffic(buses), 1000.0);
    EXPECT_TRUE(r.ok) << r.message;
    ASSERT_EQ(r.loads.size(), 4u);
    for (const BusLoad& l : r.loads) EXPECT_NEAR(l.utilization, 3 * (135 + 115) * 1000.0 / 1e6, 1e-12);
  }
}

// The whole robot: four leg buses at 75 %, the IMU's own bus at 3 × 135 bits per period.
TEST(BusBudget, RobotConfigsFitAtOneKilohertzAndNotWithTheImuOnALegBus) {
  auto robot = model::loadRobot(test::robotConfigPath("a30"));
  runtime::BusBudget b = runtime::busBudget(robot.config, 1000.0);
  EXPECT_TRUE(b.ok) << b.message;
  ASSERT_EQ(b.loads.size(), 5u);
  EXPECT_NEAR(b.loads[4].utilization, 0.405, 1e-12);
  robot.config.imu_bus = 0;
  b = runtime::busBudget(robot.config, 1000.0);
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.message.find("bus 0: 1155 kbit/s at 1000 Hz = 115.5 %"), std::string::npos) << b.message;
  // At 400 Hz the same bus carries (750 + 405) · 0.4 = 462 kbit/s: allowed.
  EXPECT_TRUE(runtime::busBudget(robot.config, 400.0).ok);
}

TEST(BusBudget, OverBudgetIsRefusedWithTheNumbers) {
  // Six motors on one bus at 1 kHz, 8-byte replies: 6 × 270 bits × 1 kHz = 1620 kbit/s.
  const BudgetResult r = checkBudget(motorTraffic({0, 0, 0, 0, 0, 0, 1}, 8), 1000.0);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("bus 0: 1620 kbit/s at 1000 Hz = 162.0 %"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("bus 1"), std::string::npos);
  // Three motors with 8-byte replies need 810 kbit/s: over 80 %, under 85 %.
  EXPECT_FALSE(checkBudget(motorTraffic({0, 0, 0}, 8), 1000.0).ok);
  EXPECT_TRUE(checkBudget(motorTraffic({0, 0, 0}, 8), 1000.0, 1e6, 0.85).ok);
  EXPECT_TRUE(checkBudget(motorTraffic({0, 0, 0}, 8), 400.0).ok);
}

}  // namespace
}  // namespace pronk::can
