// Operator command validation: each kind of bad message rejected and counted by its reason,
// out-of-range motion clamped, the e-stop honoured whatever else is wrong. Commands that name
// their period: only where scheduling is on, each taken in its period in arrival order.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

// A command naming its period (at_utime) is for a controller that schedules (lockstep tests); any
// other rejects it, and a negative period is rejected everywhere.
TEST(OperatorCommand, APeriodNamedIsTakenOnlyWhereSchedulingIsOn) {
  CommandValidator plain({}, {"trot"});
  CommandLimits on;
  on.scheduled = true;
  CommandValidator scheduling(on, {"trot"});
  OperatorCommand out;
  bool estop = false;
  pronk_lcm::command_t m = good(1);
  m.at_utime = 2'000'000;
  EXPECT_FALSE(plain.validate(m, kNow, out, estop));
  EXPECT_EQ(plain.lastRejection(), Rejection::kUnscheduled);
  EXPECT_NE(plain.explainRejection(m, kNow).find("--scheduled-commands"), std::string::npos);
  EXPECT_TRUE(scheduling.validate(m, kNow, out, estop));
  m = good(2);
  m.at_utime = -5;
  EXPECT_FALSE(scheduling.validate(m, kNow, out, estop));
  EXPECT_EQ(scheduling.explainRejection(m, kNow), "names a negative period (at_utime < 0)");
  m = good(3);  // no period: on receipt, either way
  EXPECT_TRUE(plain.validate(m, kNow, out, estop));
  EXPECT_TRUE(scheduling.validate(m, kNow, out, estop));
}

ReceivedCommand named(std::int64_t sequence, std::int64_t at_us, bool estop = false) {
  ReceivedCommand c;
  c.accepted = true;
  c.sequence = sequence;
  c.at_us = at_us;
  c.estop = estop;
  return c;
}

// Periods of 1 ms from t = 0: each command comes out in the first period at or after the one it
// names, in arrival order (one due behind a waiting one waits), an e-stop is taken at once, and
// a period too far ahead is rejected at once.
TEST(CommandSchedule, EachCommandIsTakenInItsPeriodInArrivalOrder) {
  CommandSchedule s(5'000'000);
  bool estop_now = true;
  ASSERT_TRUE(s.add(named(1, 0), 0, estop_now));  // an operator's: now
  EXPECT_FALSE(estop_now);
  ASSERT_TRUE(s.add(named(2, 3'000), 0, estop_now));
  ASSERT_TRUE(s.add(named(3, 1'000), 0, estop_now));  // due earlier, but behind 2
  ASSERT_TRUE(s.add(named(4, 3'000, true), 0, estop_now));
  EXPECT_TRUE(estop_now);                                    // its e-stop now, the rest of it at 3 ms
  ASSERT_TRUE(s.add(named(5, 9'000'000), 0, estop_now));     // beyond 5 s: rejected, but behind 4
  std::vector<std::pair<std::int64_t, std::int64_t>> taken;  // (period, sequence)
  ReceivedCommand out;
  for (std::int64_t now = 0; now <= 10'000; now += 1'000)
    while (s.takeDue(now, out)) {
      taken.emplace_back(now, out.sequence);
      if (out.sequence == 5) {
        EXPECT_FALSE(out.accepted);
        EXPECT_EQ(out.rejection, Rejection::kTooFarAhead);
      }
    }
  const std::vector<std::pair<std::int64_t, std::int64_t>> want = {
      {0, 1}, {3'000, 2}, {3'000, 3}, {3'000, 4}, {3'000, 5}};
  EXPECT_EQ(taken, want);
  EXPECT_EQ(s.waiting(), 0u);
  // An e-stop acts at once: in a command due now behind one that waits, and in one rejected as
  // too far ahead; not when its command is itself taken now (the loop takes it with the command).
  ASSERT_TRUE(s.add(named(6, 0, true), 0, estop_now));
  EXPECT_FALSE(estop_now);
  ASSERT_TRUE(s.takeDue(0, out));
  ASSERT_TRUE(s.add(named(7, 2'000), 0, estop_now));
  ASSERT_TRUE(s.add(named(8, 0, true), 0, estop_now));
  EXPECT_TRUE(estop_now);
  ASSERT_TRUE(s.add(named(9, 9'000'000, true), 0, estop_now));
  EXPECT_TRUE(estop_now);
  while (s.takeDue(2'000, out)) {
  }
  EXPECT_EQ(s.waiting(), 0u);
  // Full: the 33rd waits where it was.
  for (int i = 0; i < 32; ++i) ASSERT_TRUE(s.add(named(10 + i, 1'000'000), 0, estop_now));
  EXPECT_TRUE(s.full());
  EXPECT_FALSE(s.add(named(99, 0), 0, estop_now));
  EXPECT_EQ(s.waiting(), 32u);
}

}  // namespace
}  // namespace pronk::runtime
