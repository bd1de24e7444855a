// The virtual MIT-mode driver behaves like the firmware it stands for.
#include <gtest/gtest.h>

#include "sim/motor_driver.hpp"

namespace pronk::sim {
namespace {

using can::CanFrame;
namespace mit = can::mit;

DriverSpec spec(int direction = 1, double zero = 0.0) {
  DriverSpec s{.joint = std::string("J")};  // (assigning a literal trips GCC 12's -Wrestrict bug)
  s.id = 5;
  s.ranges = mit::findActuator("ak80-9");
  s.direction = direction;
  s.zero_offset = zero;
  s.torque_limit = 17.0;
  s.speed_limit = 20.0;
  return s;
}

CanFrame command(const mit::Command& c) {
  CanFrame f;
  mit::encodeCommand(c, *mit::findActuator("ak80-9"), 5, f);
  return f;
}

const double kTorqueStep = 36.0 / 4095;  // ak80-9 t_ff quantization

TEST(VirtualDriver, LimpUntilMotorModeAndAnswersEveryFrame) {
  VirtualMotorDriver d(spec(), DriverModel{});
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 5.0}), 0.0);
  EXPECT_TRUE(d.replyDue());
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.001), 0.0);
  d.reply(0.0, 0.0);
  EXPECT_FALSE(d.replyDue());
  CanFrame junk;
  junk.id = 5;
  junk.len = 3;
  d.onFrame(junk, 0.001);
  EXPECT_TRUE(d.replyDue());
  EXPECT_EQ(d.commandsRefused(), 1u);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.002);
  EXPECT_TRUE(d.enabled());
  // Entering motor mode clears the last command: no torque until one arrives.
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.003), 0.0);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 5.0}), 0.003);
  EXPECT_NEAR(d.jointTorque(0.0, 0.0, 0.004), 5.0, kTorqueStep);
  d.onFrame(mit::specialFrame(mit::Special::kExitMotorMode, 5), 0.005);
  EXPECT_FALSE(d.enabled());
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.006), 0.0);
}

// τ = kp (p_des − θ) + kd (v_des − ω) + t_ff on the motor side; direction −1 mirrors it.
TEST(VirtualDriver, ImpedanceLawWithDirectionAndZeroOffset) {
  for (int dir : {1, -1}) {
    VirtualMotorDriver d(spec(dir, 0.3), DriverModel{});
    d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
    d.onFrame(command({1.0, 0.5, 5.0, 0.5, 1.0}), 0.0);
    const double q = 0.2, qd = -0.4;                       // joint side
    const double theta = dir * q + 0.3, omega = dir * qd;  // motor side
    const mit::Command c = *mit::decodeCommand(command({1.0, 0.5, 5.0, 0.5, 1.0}), *mit::findActuator("ak80-9"));
    const double tau_m = c.kp * (c.p_des - theta) + c.kd * (c.v_des - omega) + c.t_ff;
    EXPECT_NEAR(d.jointTorque(q, qd, 0.001), dir * tau_m, 1e-12) << dir;
  }
}

TEST(VirtualDriver, TorqueAndTorqueSpeedLimits) {
  VirtualMotorDriver d(spec(), DriverModel{});
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  d.onFrame(command({0.0, 0.0, 500.0, 0.0, 0.0}), 0.0);
  EXPECT_NEAR(d.jointTorque(-1.0, 0.0, 0.001), 17.0, 1e-12);  // 500 N·m asked, 17 allowed
  EXPECT_NEAR(d.jointTorque(1.0, 0.0, 0.001), -17.0, 1e-12);
  // Motoring at 25 rad/s: between the 20 rad/s limit and 30 no-load, half torque.
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 10.0}), 0.001);
  EXPECT_NEAR(d.jointTorque(0.0, 25.0, 0.002), 0.5 * 10.0, 0.5 * kTorqueStep);
  EXPECT_NEAR(d.jointTorque(0.0, 31.0, 0.002), 0.0, 1e-12);
  // Braking is not limited.
  EXPECT_NEAR(d.jointTorque(0.0, -25.0, 0.002), 10.0, kTorqueStep);
}

TEST(VirtualDriver, FrictionOpposesMotionEvenWhenLimp) {
  DriverModel m;
  m.coulomb_friction = 0.2;
  m.viscous_friction = 0.05;
  VirtualMotorDriver d(spec(-1), m);
  EXPECT_NEAR(d.jointTorque(0.0, 2.0, 0.0), -(0.2 + 0.1), 1e-6);
  EXPECT_NEAR(d.jointTorque(0.0, -2.0, 0.0), 0.2 + 0.1, 1e-6);
}

// As the firmware's CAN timeout: limp without commands, still in motor mode, and the next command
// acts again.
TEST(VirtualDriver, WatchdogGoesLimpWithoutCommandsAndTheNextOneActs) {
  DriverModel m;
  m.watchdog_s = 0.05;
  VirtualMotorDriver d(spec(), m);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.0);
  EXPECT_GT(d.jointTorque(0.0, 0.0, 0.04), 2.9);
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.051), 0.0);
  EXPECT_TRUE(d.enabled());
  EXPECT_EQ(d.watchdogTrips(), 1u);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.06);
  EXPECT_GT(d.jointTorque(0.0, 0.0, 0.061), 2.9);
}

// Rest mode (after exit motor mode, or a reset): every frame answered, nothing acts, the reply's
// torque is zero; enter motor mode acts only from rest, and in motor mode changes nothing.
TEST(VirtualDriver, RestModeAnswersWithZeroTorqueAndEnterActsOnlyFromRest) {
  DriverModel m;
  VirtualMotorDriver d(spec(), m);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.0);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.001);  // in motor mode: no effect
  EXPECT_GT(d.jointTorque(0.0, 0.0, 0.001), 2.9);
  d.rest();
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.002);
  EXPECT_TRUE(d.replyDue());
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.002), 0.0);
  const auto r = mit::decodeReply(d.reply(0.0, 0.0), *mit::findActuator("ak80-9"));
  ASSERT_TRUE(r);
  EXPECT_LT(std::abs(r->t), 0.05);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.003);
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.003), 0.0);  // commands zero until the next one
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.004);
  EXPECT_GT(d.jointTorque(0.0, 0.0, 0.004), 2.9);
}

TEST(VirtualDriver, RepliesEncodeTheTrueStateAndSetZeroWorks) {
  DriverModel m;
  m.encoder_bits = 14;
  const double step = 2 * M_PI / 16384;
  VirtualMotorDriver d(spec(-1, 0.5), m);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 2.0}), 0.0);
  const double tau = d.jointTorque(0.7, 1.5, 0.001);
  const auto r = mit::decodeReply(d.reply(0.7, 1.5), *mit::findActuator("ak80-9"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->motor_id, 5);
  EXPECT_NEAR(r->p, -0.7 + 0.5, step / 2 + 25.0 / 65535);
  EXPECT_NEAR(r->v, -1.5, 100.0 / 4095);
  EXPECT_NEAR(r->t, -tau, 36.0 / 4095);  // motor side torque
  d.onFrame(mit::specialFrame(mit::Special::kSetZero, 5), 0.002);
  d.jointTorque(0.7, 0.0, 0.003);
  EXPECT_NEAR(mit::decodeReply(d.reply(0.7, 0.0), *mit::findActuator("ak80-9"))->p, 0.0, 25.0 / 65535);
}

TEST(VirtualDriver, SilentAndGarbageFaults) {
  VirtualMotorDriver d(spec(), DriverModel{});
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.0);
  d.setSilent(true);
  d.reply(0, 0);
  d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.001);
  EXPECT_FALSE(d.replyDue());
  EXPECT_DOUBLE_EQ(d.jointTorque(0.0, 0.0, 0.002), 0.0);
  d.setSilent(false);
  d.setGarbage(true);
  const CanFrame a = d.reply(0, 0), b = d.reply(0, 0);
  EXPECT_EQ(a.len, 6);
  EXPECT_NE(std::vector<std::uint8_t>(a.data.begin(), a.data.end()),
            std::vector<std::uint8_t>(b.data.begin(), b.data.end()));
}

// A driver behind a transmission (the knee's belt): the emulator decodes with the firmware's
// table at the driver and applies the ratio itself, so a command through the controller's
// joint-side table lands on the joint as the impedance it asked for.
TEST(VirtualDriver, BehindABeltTheJointGetsTheJointSideImpedance) {
  const mit::ActuatorRanges& knee = *mit::findActuator("mini-cheetah-knee");
  DriverSpec s = spec();
  s.ranges = mit::findActuator(knee.driver);
  s.ratio = knee.ratio;
  s.torque_limit = 26.0;
  s.speed_limit = 25.8;
  DriverModel m;
  m.coulomb_friction = 0.0;
  m.viscous_friction = 0.0;
  VirtualMotorDriver d(s, m);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  CanFrame f;
  ASSERT_EQ(mit::encodeCommand({-1.0, 0.0, 40.0, 0.8, 1.5}, knee, 5, f), mit::EncodeStatus::kOk);
  d.onFrame(f, 0.0);
  // 40 N·m/rad × 0.1 rad − 0.8 N·m·s/rad × 0.5 rad/s + 1.5 N·m.
  EXPECT_NEAR(d.jointTorque(-1.1, 0.5, 0.001), 4.0 - 0.4 + 1.5, 0.05);
  // Its reply reads back the joint's state through the same table.
  const auto r = mit::decodeReply(d.reply(-1.1, 0.5), knee);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->p, -1.1, 1e-3);
  EXPECT_NEAR(r->v, 0.5, 0.02);
  EXPECT_NEAR(r->t, (4.0 - 0.4 + 1.5), 0.06);
}

// After a power cycle the single-turn rotor encoder knows the output only to within one rotor
// turn (2π / 9 behind the AK80-9's 9:1): the position reads the rotor turn nearest the zero, and
// the driver is back in rest mode. Expected readings from the turn count, k = round(θ / turn).
TEST(VirtualDriver, APowerCycleReadsTheRotorTurnNearestTheZero) {
  const double turn = 2 * M_PI / 9;
  auto reads = [](VirtualMotorDriver& d, double q, const mit::ActuatorRanges& table) {
    return mit::decodeReply(d.reply(q, 0.0), table)->p;
  };
  const mit::ActuatorRanges& ak80 = *mit::findActuator("ak80-9");
  for (const double q : {0.2, 0.5, -1.3, 3.0}) {
    for (const int dir : {1, -1}) {
      SCOPED_TRACE(testing::Message() << "q " << q << " direction " << dir);
      VirtualMotorDriver d(spec(dir, 0.1), DriverModel{});
      d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
      d.onFrame(command({0.0, 0.0, 0.0, 0.0, 3.0}), 0.0);
      const double theta = dir * q + 0.1;
      EXPECT_NEAR(reads(d, q, ak80), theta, 1e-3);
      d.powerCycle(q);
      EXPECT_FALSE(d.enabled());
      EXPECT_DOUBLE_EQ(d.jointTorque(q, 0.0, 0.001), 0.0);
      const double k = std::round(theta / turn);
      EXPECT_NEAR(reads(d, q, ak80), theta - k * turn, 1e-3);
      // From then on the error is a constant k turns: the joint moves, the reading follows.
      EXPECT_NEAR(reads(d, q + 0.05, ak80), theta + dir * 0.05 - k * turn, 1e-3);
    }
  }
  // Behind the knee's belt (r ≈ 1.556) a rotor turn of the Mini Cheetah's 6:1 is 2π / 6 at the
  // driver, 2π / (6 r) at the joint.
  const mit::ActuatorRanges& knee = *mit::findActuator("mini-cheetah-knee");
  DriverSpec s = spec();
  s.ranges = mit::findActuator(knee.driver);
  s.ratio = knee.ratio;
  VirtualMotorDriver d(s, DriverModel{});
  d.powerCycle(-1.2);
  const double joint_turn = 2 * M_PI / (6 * knee.ratio);
  EXPECT_NEAR(reads(d, -1.2, knee), -1.2 - std::round(-1.2 / joint_turn) * joint_turn, 1e-3);
  EXPECT_GT(std::abs(reads(d, -1.2, knee) + 1.2), 0.5);
}

// A driver of another model than the config says (an AK70-10 where the config has a Mini Cheetah
// actuator): the controller's bits mean other numbers to it, and its replies other numbers to the
// controller, each by the ratio of the two tables' ranges.
TEST(VirtualDriver, AnotherModelScalesEveryFieldByTheRatioOfTheTables) {
  const mit::ActuatorRanges& said = *mit::findActuator("mini-cheetah");
  const mit::ActuatorRanges& is = *mit::findActuator("ak70-10");
  DriverSpec s = spec();
  s.ranges = &is;
  s.torque_limit = 100.0;
  DriverModel m;
  m.speed_margin = 10.0;
  VirtualMotorDriver d(s, m);
  d.onFrame(mit::specialFrame(mit::Special::kEnterMotorMode, 5), 0.0);
  CanFrame f;
  ASSERT_EQ(mit::encodeCommand({0.0, 0.0, 0.0, 0.0, 6.0}, said, 5, f), mit::EncodeStatus::kOk);
  d.onFrame(f, 0.0);  // 6 N·m in the Mini Cheetah's ±18
  const double tau = d.jointTorque(0.0, 0.0, 0.001);
  EXPECT_NEAR(tau, 6.0 * is.t.max / said.t.max, 0.02);  // 8.3 N·m
  const auto r = mit::decodeReply(d.reply(0.3, 2.0), said);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->p, 0.3 * said.p.max / is.p.max, 1e-3);  // both ±12.5: right
  EXPECT_NEAR(r->v, 2.0 * said.v.max / is.v.max, 0.05);  // ±50 read as ±65: 2.6 rad/s
  // Its torque comes back in its own scale, read in the Mini Cheetah's: the 6 N·m asked for again.
  EXPECT_NEAR(r->t, tau * said.t.max / is.t.max, 0.03);
}

}  // namespace
}  // namespace pronk::sim
