// Operator command validation: each kind of bad message rejected and counted by its reason,
// out-of-range motion clamped, the e-stop honoured whatever else is wrong.
#include <gtest/gtest.h>

#include <cmath>

#include "core/runtime/operator_command.hpp"

namespace pronk::runtime {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000;

pronk_lcm::command_t good(std::int64_t seq) {
  pronk_lcm::command_t m{};
  m.utime = kNow - 10'000;
  m.sequence = seq;
  m.mode = 2;
  m.v_x = 0.4;
  m.gait = "trot";
  return m;
}

TEST(OperatorCommand, AGoodCommandPassesUnchanged) {
  CommandValidator v({}, {"stand", "trot"});
  OperatorCommand out;
  bool estop = true;
  ASSERT_TRUE(v.validate(good(1), kNow, out, estop));
  EXPECT_FALSE(estop);
  EXPECT_EQ(out.mode, CommandMode::kWalk);
  EXPECT_DOUBLE_EQ(out.v_x, 0.4);
  EXPECT_EQ(out.gait, 1);
  EXPECT_EQ(v.accepted(), 1u);
  EXPECT_EQ(v.clamped(), 0u);
}

TEST(OperatorCommand, EachBadMessageIsRejectedAndCountedByItsReason) {
  CommandValidator v({}, {"trot"});
  OperatorCommand out;
  out.v_x = 123.0;  // untouched by rejected messages
  bool estop = false;
  struct Case {
    Rejection why;
    void (*spoil)(pronk_lcm::command_t&);
  };
  const Case cases[] = {
      {Rejection::kNonFinite, [](pronk_lcm::command_t& m) { m.v_y = std::nan(""); }},
      {Rejection::kNonFinite, [](pronk_lcm::command_t& m) { m.yaw_rate = INFINITY; }},
      {Rejection::kMode, [](pronk_lcm::command_t& m) { m.mode = 9; }},
      {Rejection::kMode, [](pronk_lcm::command_t& m) { m.mode = -1; }},
      {Rejection::kGait, [](pronk_lcm::command_t& m) { m.gait = "moonwalk"; }},
      {Rejection::kStale, [](pronk_lcm::command_t& m) { m.utime = kNow - 1'000'000; }},
      {Rejection::kFuture, [](pronk_lcm::command_t& m) { m.utime = kNow + 1'000'000; }},
  };
  std::int64_t seq = 10;
  for (const Case& c : cases) {
    pronk_lcm::command_t m = good(++seq);
    c.spoil(m);
    const std::uint64_t before = v.rejected(c.why);
    EXPECT_FALSE(v.validate(m, kNow, out, estop)) << rejectionName(c.why);
    EXPECT_EQ(v.rejected(c.why), before + 1) << rejectionName(c.why);
  }
  EXPECT_EQ(out.v_x, 123.0);
  // Order: a replayed or older sequence number is dropped.
  ASSERT_TRUE(v.validate(good(100), kNow, out, estop));
  EXPECT_FALSE(v.validate(good(100), kNow, out, estop));
  EXPECT_FALSE(v.validate(good(99), kNow, out, estop));
  EXPECT_EQ(v.rejected(Rejection::kReordered), 2u);
  EXPECT_EQ(v.rejectedTotal(), 9u);
}

TEST(OperatorCommand, MotionBeyondTheLimitsIsClamped) {
  CommandLimits lim;
  CommandValidator v(lim, {});
  pronk_lcm::command_t m = good(1);
  m.gait.clear();
  m.v_x = 5.0;
  m.v_y = -3.0;
  m.yaw_rate = 9.0;
  m.body_height = 2.0;
  OperatorCommand out;
  bool estop = false;
  ASSERT_TRUE(v.validate(m, kNow, out, estop));
  EXPECT_DOUBLE_EQ(out.v_x, lim.v_x);
  EXPECT_DOUBLE_EQ(out.v_y, -lim.v_y);
  EXPECT_DOUBLE_EQ(out.yaw_rate, lim.yaw_rate);
  EXPECT_DOUBLE_EQ(out.body_height, lim.height_max);
  EXPECT_EQ(out.gait, -1);
  EXPECT_EQ(v.clamped(), 1u);
}

TEST(OperatorCommand, AnEStopCountsEvenInARejectedMessage) {
  CommandValidator v({}, {});
  pronk_lcm::command_t m = good(1);
  m.estop = true;
  m.v_x = std::nan("");
  OperatorCommand out;
  bool estop = false;
  EXPECT_FALSE(v.validate(m, kNow, out, estop));
  EXPECT_TRUE(estop);
}

}  // namespace
}  // namespace pronk::runtime
