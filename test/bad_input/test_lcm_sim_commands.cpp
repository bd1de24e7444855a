// Bad input at the emulator's LCM boundary (PRONK_SIM_COMMAND): malformed datagrams are counted
// and change nothing (one used to abort the emulator, as on PRONK_COMMAND); commands that decode
// but name no action, joint or bus, or carry a non-finite or out-of-range value, are rejected
// by reason (a typo in a fault test used to be silently a no-op).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware_if/lcm_inbox.hpp"
#include "pronk_lcm/command_t.hpp"
#include "sim/sim_command.hpp"
#include "test/bad_input/lcm_datagrams.hpp"

namespace pronk::sim {
namespace {

const std::vector<std::string> kJoints = {"LF_HAA", "LF_HFE", "LF_KFE"};

pronk_lcm::sim_command_t push() {
  pronk_lcm::sim_command_t m{};
  m.action = "push";
  m.joint = "LF_HFE";
  m.force[0] = 100.0;
  m.duration = 0.2;
  return m;
}

TEST(BadLcmSimCommand, EveryMalformedDatagramIsCountedAndChangesNothing) {
  const test::Bytes good = test::encode(push());
  pronk_lcm::command_t other{};
  const auto cases = test::badDatagrams(good, 0, test::encode(other));  // no string at the end
  lcmio::LcmInbox inbox("test", "PRONK_SIM_COMMAND");
  inbox.log_interval = 1e9;
  int handled = 0;
  std::uint64_t n = 0;
  for (const auto& c : cases) {
    if (c.what.rfind("string", 0) == 0) continue;  // sim_command_t ends in a double
    SCOPED_TRACE(c.what);
    EXPECT_NO_THROW(inbox.receive<pronk_lcm::sim_command_t>(c.bytes.data(), c.bytes.size(),
                                                            [&](const pronk_lcm::sim_command_t&) { ++handled; }));
    EXPECT_EQ(inbox.counters().undecodable, ++n);
  }
  EXPECT_EQ(handled, 0);
  // The action string's length field (after the 8-byte fingerprint and utime): 0 used to throw.
  test::Bytes b = good;
  test::putInt32(b, 16, 0);
  EXPECT_NO_THROW(
      inbox.receive<pronk_lcm::sim_command_t>(b.data(), b.size(), [&](const pronk_lcm::sim_command_t&) { ++handled; }));
  EXPECT_EQ(handled, 0);
  EXPECT_EQ(inbox.counters().undecodable, n + 1);
  inbox.receive<pronk_lcm::sim_command_t>(good.data(), good.size(),
                                          [&](const pronk_lcm::sim_command_t&) { ++handled; });
  EXPECT_EQ(handled, 1);
}

TEST(BadLcmSimCommand, EachBadCommandIsRejectedByItsReason) {
  struct Case {
    SimRejection why;
    void (*spoil)(pronk_lcm::sim_command_t&);
  };
  const Case cases[] = {
      {SimRejection::kAction, [](pronk_lcm::sim_command_t& m) { m.action = "explode"; }},
      {SimRejection::kAction, [](pronk_lcm::sim_command_t& m) { m.action = ""; }},
      {SimRejection::kJoint,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "silence";
         m.joint = "XX_KFE";
       }},
      {SimRejection::kJoint,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "power_cycle";
         m.joint = "";
       }},
      {SimRejection::kBus,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "unplug";
         m.bus = 99;
       }},
      {SimRejection::kBus,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "replug";
         m.bus = -1;
       }},
      {SimRejection::kNonFinite, [](pronk_lcm::sim_command_t& m) { m.force[1] = std::nan(""); }},
      {SimRejection::kNonFinite, [](pronk_lcm::sim_command_t& m) { m.duration = INFINITY; }},
      {SimRejection::kRange, [](pronk_lcm::sim_command_t& m) { m.force[2] = 1e308; }},
      {SimRejection::kRange, [](pronk_lcm::sim_command_t& m) { m.torque[0] = -2000; }},
      {SimRejection::kRange, [](pronk_lcm::sim_command_t& m) { m.duration = 0.0; }},
      {SimRejection::kRange, [](pronk_lcm::sim_command_t& m) { m.duration = 60.0; }},
      {SimRejection::kRange,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "frame_loss";
         m.value = 1.5;
       }},
      {SimRejection::kRange,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "extra_delay";
         m.value = 1e308;
       }},
      {SimRejection::kNonFinite,
       [](pronk_lcm::sim_command_t& m) {
         m.action = "extra_delay";
         m.value = std::nan("");
       }},
  };
  SimCommandValidator v(kJoints, {0, 4});
  for (const Case& c : cases) {
    pronk_lcm::sim_command_t m = push();
    c.spoil(m);
    SimCommand out;
    out.value = 42.0;
    SCOPED_TRACE(simRejectionName(c.why));
    EXPECT_FALSE(v.validate(m, out));
    EXPECT_EQ(v.lastRejection(), c.why);
    EXPECT_EQ(out.value, 42.0);  // untouched
  }
  EXPECT_EQ(v.rejectedTotal(), std::size(cases));
  EXPECT_EQ(v.accepted(), 0u);
}

TEST(BadLcmSimCommand, GoodCommandsPassExactly) {
  SimCommandValidator v(kJoints, {0, 4});
  SimCommand out;
  ASSERT_TRUE(v.validate(push(), out));
  EXPECT_EQ(out.action, SimCommand::Action::kPush);
  EXPECT_EQ(out.force_W, Eigen::Vector3d(100, 0, 0));
  EXPECT_EQ(out.duration, 0.2);
  pronk_lcm::sim_command_t m{};
  m.action = "silence";
  m.joint = "LF_KFE";
  ASSERT_TRUE(v.validate(m, out));
  EXPECT_EQ(out.joint, 2);
  m.action = "power_cycle";
  m.joint = "LF_HFE";
  ASSERT_TRUE(v.validate(m, out));
  EXPECT_EQ(out.action, SimCommand::Action::kPowerCycle);
  EXPECT_EQ(out.joint, 1);
  m.action = "unplug";
  m.bus = 4;
  ASSERT_TRUE(v.validate(m, out));
  EXPECT_EQ(out.bus, 4);
  m.action = "frame_loss";
  m.value = 1.0;
  ASSERT_TRUE(v.validate(m, out));
  EXPECT_EQ(out.value, 1.0);
}

}  // namespace
}  // namespace pronk::sim
