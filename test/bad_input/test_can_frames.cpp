// Bad input at the controller's CAN boundary, on a real bus (the userspace bus, in a network
// namespace of its own): frames that another master sends to our motors are counted as foreign
// with the joint they address (they used to be obeyed by the drivers and unseen by the
// controller); frames from no motor of ours are counted as unknown; a reply that does not decode
// is counted as malformed. None of them changes a reading.
#include <gtest/gtest.h>

#include "core/runtime/robot_io.hpp"
#include "firmware_if/bus_factory.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::runtime {
namespace {

// The a30's hardware interface on its own buses, and a second node on the bus of one joint.
struct BusWithAnotherNode {
  BusWithAnotherNode(const std::string& base, const char* joint)
      : robot(model::loadRobot(test::robotConfigPath("a30"))),
        io(robot, base, false),
        j(robot.model.jointIndex(joint)),
        m(robot.config.motors[static_cast<std::size_t>(j)]),
        other(can::openBus(can::busSpec(base, m.bus))) {}
  model::Robot robot;
  RobotIo io;
  int j;
  model::MotorMapEntry m;
  std::unique_ptr<can::CanBus> other;
};

TEST(BadCanFrames, AnotherMastersCommandsAreForeign) {
  BusWithAnotherNode b("udp:239.74.163.9:25100", "LF_KFE");
  RobotIo& io = b.io;
  const int j = b.j;
  const model::MotorMapEntry& m = b.m;
  auto& other = b.other;
  const auto id = static_cast<std::uint32_t>(m.id);
  ASSERT_TRUE(other->send(can::mit::specialFrame(can::mit::Special::kEnterMotorMode, id)));
  can::CanFrame cmd;
  ASSERT_EQ(can::mit::encodeCommand({0.3, 0.0, 20.0, 1.0, 0.0}, *can::mit::findActuator(m.model), id, cmd),
            can::mit::EncodeStatus::kOk);
  ASSERT_TRUE(other->send(cmd));
  can::CanFrame stray;  // a "reply" from a motor id nobody has
  stray.id = 0;
  stray.len = 6;
  stray.data[0] = 0x7e;
  ASSERT_TRUE(other->send(stray));
  io.read(can::monotonicNs() + 200000000);
  EXPECT_EQ(io.readings().foreign_commands, 2);
  EXPECT_EQ(io.readings().foreign_joint, j);
  EXPECT_EQ(io.stats().foreign_commands, 2u);
  EXPECT_EQ(io.stats().unknown_frames, 1u);
  EXPECT_EQ(io.readings().q[j], 0.0);  // nothing read from them
  // The next period starts clean: the count is per period.
  io.read(can::monotonicNs() + 20000000);
  EXPECT_EQ(io.readings().foreign_commands, 0);
  EXPECT_EQ(io.stats().foreign_commands, 2u);
}

// Our own commands are never foreign: a bus does not hand a process the frames it sent.
TEST(BadCanFrames, OurOwnCommandsAreNotForeign) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  RobotIo io(robot, "udp:239.74.163.9:25200", false);
  std::vector<JointCommand> cmd(static_cast<std::size_t>(robot.model.nj));
  io.sendSpecial(can::mit::Special::kEnterMotorMode);
  io.write(cmd);
  io.read(can::monotonicNs() + 100000000);
  EXPECT_EQ(io.stats().foreign_commands, 0u);
}

// Two nodes answering on one id (a wrongly set driver, a swapped node): more replies than the
// frames sent, and their positions disagree. Counted; the first reply of the period stands.
TEST(BadCanFrames, DuplicateAndConflictingRepliesAreCounted) {
  BusWithAnotherNode b("udp:239.74.163.9:25500", "RF_HFE");
  const model::Robot& robot = b.robot;
  RobotIo& io = b.io;
  const int j = b.j;
  const model::MotorMapEntry& m = b.m;
  auto& other = b.other;
  std::vector<JointCommand> cmd(static_cast<std::size_t>(robot.model.nj));
  io.write(cmd);  // one frame to each driver this period
  const can::mit::ActuatorRanges& ranges = *can::mit::findActuator(m.model);
  auto reply = [&](double p) {
    can::CanFrame f;
    can::mit::Reply r;
    r.motor_id = static_cast<std::uint8_t>(m.id);
    r.p = p;
    can::mit::encodeReply(r, ranges, 0, f);
    return f;
  };
  ASSERT_TRUE(other->send(reply(0.2)));
  ASSERT_TRUE(other->send(reply(0.2)));  // a duplicate, agreeing
  ASSERT_TRUE(other->send(reply(0.9)));  // a duplicate, disagreeing
  io.read(can::monotonicNs() + 200000000);
  EXPECT_EQ(io.stats().duplicate_replies, 2u);
  EXPECT_EQ(io.stats().conflicting_replies, 1u);
  EXPECT_NEAR(io.readings().q[j], m.direction * (0.2 - m.zero_offset), 1e-3);
}

// A command beyond what the actuator's fields can carry goes out clamped to the range (the
// firmware would read the top of the scale anyway) and is counted with its joint, not sent
// silently.
TEST(BadCanFrames, CommandsBeyondTheActuatorRangeAreCountedClamped) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  RobotIo io(robot, "udp:239.74.163.9:25700", false);
  std::vector<JointCommand> cmd(static_cast<std::size_t>(robot.model.nj));
  io.write(cmd);
  EXPECT_EQ(io.stats().clamped_commands, 0u);
  EXPECT_EQ(io.stats().clamped_joint, -1);
  const int j = robot.model.jointIndex("RH_HFE");
  cmd[static_cast<std::size_t>(j)].tau_ff = 75.0;  // pronk-d40 carries ±60 N·m
  io.write(cmd);
  io.write(cmd);
  EXPECT_EQ(io.stats().clamped_commands, 2u);
  EXPECT_EQ(io.stats().clamped_joint, j);
}

}  // namespace
}  // namespace pronk::runtime
