// The emulator closed over CAN in lockstep, on the bus kind named by PRONK_TEST_BUS (`udp:...`
// inside test/support/in-netns, or `vcan0` where vcan exists). PRONK_TEST_LCM names an LCM URL
// for the ground-truth checks ("" to skip them). The suite EmulatorWorld checks the simulated
// world alone (a slope, a push, the IMU's noise, a badly set-up robot), which the bus under it
// does not change: it runs over the userspace bus only (test/CMakeLists.txt).
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdlib>
#include <cstring>

#include "core/model/algorithms.hpp"
#include "core/model/robot_config.hpp"
#include "firmware_if/bus_factory.hpp"
#include "firmware_if/lcm_subscribe.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "pronk_lcm/ground_truth_t.hpp"
#include "pronk_lcm/sim_command_t.hpp"
#include "sim/emulator.hpp"
#include "test/support/child_process.hpp"
#include "test/support/emulator_thread.hpp"
#include "test/support/lockstep_client.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::sim {
namespace {

std::string lcmUrl() {
  const char* s = std::getenv("PRONK_TEST_LCM");
  return s != nullptr ? s : "";
}

using Running = test::EmulatorThread;

// Lockstep on a port range (or vcan) of its own, without LCM.
EmulatorOptions options(int offset) {
  EmulatorOptions o;
  o.bus = test::testBus(offset);
  o.lcm_url = "";
  return o;
}

struct Gains {
  double kp, kd;
};
// Joint PD stiff and damped enough that the stance settles (a softly damped stance sways at ~2 Hz).
Gains gainsFor(const model::Robot& r) {
  return r.model.total_mass > 20 ? Gains{200.0, 10.0} : Gains{50.0, 2.5};
}

// PD on the nominal stance through the drivers' impedance law, for n periods.
bool hold(test::LockstepClient& c, const model::Robot& r, int n) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(r.model.nj);
  const Gains g = gainsFor(r);
  for (int k = 0; k < n; ++k) {
    if (!c.command(r.config.nominal_joints, zero, g.kp, g.kd, zero)) return false;
  }
  return true;
}

TEST(Emulator, HoldsTheStanceAndAnswersEveryPeriod) {
  for (const char* name : {"a30", "m9"}) {
    SCOPED_TRACE(name);
    const model::Robot robot = model::loadRobot(test::robotConfigPath(name));
    EmulatorOptions o = options(name[0] == 'a' ? 0 : 1);
    Running run(robot, flatWorld(), o);
    test::LockstepClient client(robot, o.bus);
    ASSERT_TRUE(client.enterMotorMode());
    ASSERT_TRUE(hold(client, robot, 2500));
    run.halt();
    Eigen::VectorXd q, u;
    run.emulator.world().getState(q, u);
    EXPECT_NEAR(q[2], robot.config.nominal_base_height, 0.03);
    EXPECT_LT(u.norm(), 0.05);
    // Replies carry the true joint state (to the encoder's and codec's resolution).
    EXPECT_LT((client.q - q.tail(robot.model.nj)).cwiseAbs().maxCoeff(), 1e-3);
    // At rest the IMU feels gravity as an upward specific force in its own axes.
    ASSERT_TRUE(client.imu);
    EXPECT_LT((client.imu->f_B - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.1);
    EXPECT_LT(client.imu->omega_B.norm(), 0.01);
    EXPECT_EQ(run.emulator.periods(), 2501u);
    EXPECT_EQ(run.emulator.stats().incomplete_periods, 0u);
    EXPECT_EQ(client.malformed_replies, 0u);
  }
}

// On a slope the robot starts tilted with the ground, its feet on it (a level start put the a30's
// front feet 8 cm into a 15° slope and the contacts threw it over).
TEST(EmulatorWorld, StartsStandingOnASlope) {
  int offset = 20;  // port ranges no other test uses
  for (const char* name : {"a30", "m9"}) {
    for (const double deg : {15.0, -15.0}) {
      SCOPED_TRACE(std::string(name) + " " + std::to_string(deg));
      const model::Robot robot = model::loadRobot(test::robotConfigPath(name));
      WorldConfig w = flatWorld();
      w.terrain[0].slope_rad = deg * M_PI / 180.0;
      w.start_position = {0.3, 0.0, -1.0};
      const Eigen::Vector3d n(-std::sin(w.terrain[0].slope_rad), 0.0, std::cos(w.terrain[0].slope_rad));
      EmulatorOptions o = options(offset++);
      Running run(robot, w, o);
      Eigen::VectorXd q, u;
      run.emulator.world().getState(q, u);
      model::Data data(robot.model);
      model::forwardKinematics(robot.model, data, q);
      for (const model::Leg& l : robot.config.legs) {
        // The foot sphere's distance from the plane z = x tan(slope), along its normal.
        const double gap = n.dot(data.p_WF[l.foot_frame]) - robot.config.foot_radius;
        EXPECT_GT(gap, 0.0);
        EXPECT_LT(gap, 0.01);
      }
      test::LockstepClient client(robot, o.bus);
      ASSERT_TRUE(client.enterMotorMode());
      // The contacts settle without throwing it (joint PD alone does not hold a robot on a slope
      // for long: that is the controller's job).
      ASSERT_TRUE(hold(client, robot, 300));
      run.halt();
      run.emulator.world().getState(q, u);
      const Eigen::Quaterniond q_WB(q[6], q[3], q[4], q[5]);
      EXPECT_GT((q_WB * Eigen::Vector3d::UnitZ()).dot(n), std::cos(0.05)) << "the base stays tilted with the ground";
      EXPECT_LT(u.head<6>().norm(), 0.5) << "the base's twist";
    }
  }
}

TEST(Emulator, NoTorqueBeforeMotorMode) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  EmulatorOptions o = options(2);
  Running run(robot, flatWorld(), o);
  test::LockstepClient client(robot, o.bus);
  ASSERT_TRUE(hold(client, robot, 1000));  // commands, but never "enter motor mode"
  run.halt();
  Eigen::VectorXd q, u;
  run.emulator.world().getState(q, u);
  EXPECT_LT(q[2], robot.config.nominal_base_height - 0.1) << "the limp robot should have collapsed";
}

// Closed loop (commands computed from the replies) twice: the same trajectory, bit for bit.
TEST(Emulator, LockstepIsDeterministic) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("m9"));
  auto run_once = [&](int offset) {
    EmulatorOptions o = options(3 + offset);
    WorldConfig w = flatWorld();
    w.start_pose = sim::WorldConfig::StartPose::kLying;
    Running run(robot, w, o);
    test::LockstepClient client(robot, o.bus);
    EXPECT_TRUE(client.enterMotorMode());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.model.nj);
    for (int k = 0; k < 800; ++k) {
      // Move a fraction of the way from the measured pose towards the stance: depends on replies.
      const Eigen::VectorXd target = client.q + 0.02 * (robot.config.nominal_joints - client.q);
      EXPECT_TRUE(client.command(target, zero, 30.0, 0.8, zero));
    }
    run.halt();
    Eigen::VectorXd q, u;
    run.emulator.world().getState(q, u);
    Eigen::VectorXd s(q.size() + u.size());
    s << q, u;
    return s;
  };
  const Eigen::VectorXd a = run_once(0), b = run_once(1);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())), 0) << (a - b).norm();
}

TEST(Emulator, FaultsFromTheWorldFile) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  EmulatorOptions o = options(5);
  WorldConfig w = flatWorld();
  w.faults.frame_loss = 0.05;
  w.faults.silent_joints = {"RH_KFE"};
  w.faults.silent_after_s = 0.2;
  Running run(robot, w, o);
  test::LockstepClient client(robot, o.bus);
  client.enterMotorMode(0.2);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.model.nj);
  int missing_before = 0, rh_kfe_after = 0;
  const int rh_kfe = robot.model.jointIndex("RH_KFE");
  for (int k = 0; k < 400; ++k) {
    client.command(robot.config.nominal_joints, zero, 150, 4, zero, 0.2);
    const int answered = static_cast<int>(std::count(client.answered.begin(), client.answered.end(), true));
    if (k < 150) missing_before += 12 - answered;
    if (k > 250 && client.answered[rh_kfe]) ++rh_kfe_after;
  }
  run.halt();
  const EmulatorStats& s = run.emulator.stats();
  // 5 % loss each way: about 1 − 0.95² ≈ 9.75 % of replies missing.
  EXPECT_GT(missing_before, 0.05 * 150 * 12);
  EXPECT_LT(missing_before, 0.15 * 150 * 12);
  EXPECT_NEAR(static_cast<double>(s.frames_lost) / static_cast<double>(s.frames_in), 0.05, 0.015);
  EXPECT_EQ(rh_kfe_after, 0) << "a silenced driver answered";
}

TEST(Emulator, ImuDropoutAndUnpluggedBus) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  EmulatorOptions o = options(12);
  WorldConfig w = flatWorld();
  w.faults.imu_dropout = true;
  w.faults.imu_dropout_after_s = 0.1;
  w.faults.unplugged_buses = {1};
  w.faults.unplugged_after_s = 0.05;
  Running run(robot, w, o);
  test::LockstepClient client(robot, o.bus);
  client.enterMotorMode(1.0);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.model.nj);
  int imu_after = 0, bus1_after = 0, bus0_after = 0;
  for (int k = 0; k < 200; ++k) {
    client.command(robot.config.nominal_joints, zero, 200, 10, zero, 0.05);
    if (k > 120 && client.imu) ++imu_after;
    for (int j = 0; j < robot.model.nj; ++j) {
      if (k > 60 && client.answered[j]) ++(robot.config.motors[j].bus == 1 ? bus1_after : bus0_after);
    }
  }
  EXPECT_EQ(imu_after, 0);
  EXPECT_EQ(bus1_after, 0);
  // The other three buses keep answering (a reply late for its period counts in the next; a slow
  // machine, such as the VM, loses a few to the client's wait).
  EXPECT_GT(bus0_after, 0.9 * 139 * 9);
}

TEST(Emulator, GroundTruthOnLcm) {
  if (lcmUrl().empty()) GTEST_SKIP() << "no LCM here";
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  EmulatorOptions o;
  o.bus = test::testBus(6);
  o.lcm_url = lcmUrl();
  o.ground_truth_decimation = 10;
  lcm::LCM listener(lcmUrl());
  ASSERT_TRUE(listener.good());
  struct Sink {
    std::vector<pronk_lcm::ground_truth_t> got;
    void on(const lcm::ReceiveBuffer*, const std::string&, const pronk_lcm::ground_truth_t* m) { got.push_back(*m); }
  } sink;
  lcmio::subscribeDecoded<pronk_lcm::ground_truth_t, &Sink::on>(listener, "PRONK_GROUND_TRUTH", &sink);
  Running run(robot, flatWorld(), o);
  test::LockstepClient client(robot, o.bus);
  ASSERT_TRUE(client.enterMotorMode());
  ASSERT_TRUE(hold(client, robot, 99));
  run.halt();
  while (listener.handleTimeout(200) > 0) {
  }
  ASSERT_EQ(sink.got.size(), 10u);
  const auto& g = sink.got.back();
  EXPECT_EQ(g.periods, 100);
  EXPECT_EQ(g.utime, 100000);
  EXPECT_EQ(g.num_joints, 12);
  EXPECT_EQ(g.drivers_enabled, 12);
  Eigen::VectorXd q, u;
  run.emulator.world().getState(q, u);
  EXPECT_NEAR(g.position[2], q[2], 1e-12);
  // The CoM of ODE's bodies is the model's at the world's state (its velocity: J_CoM u), within
  // what ODE's joints give (their constraints hold to about a micrometre).
  model::Data data(robot.model);
  model::computeAll(robot.model, data, q, u);
  const Eigen::Vector3d v_com = data.J_CoM * u;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.com[i], data.p_WCoM[i], 1e-6);
    EXPECT_NEAR(g.com_velocity[i], v_com[i], 1e-5);
  }
  for (int f = 0; f < g.num_feet; ++f) {
    EXPECT_EQ(g.foot_contact[f], run.emulator.world().feet()[f].in_contact);
    EXPECT_NEAR(g.foot_force[f][2], run.emulator.world().feet()[f].force_W.z(), 1e-9);
  }
}

// A push of F for Δt changes the robot's momentum by F·Δt (free fall without gravity).
TEST(EmulatorWorld, PushChangesMomentumByTheImpulse) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  EmulatorOptions o = options(8);
  WorldConfig w = flatWorld();
  w.gravity.setZero();
  w.start_position = {0, 0, 5.0};
  w.disturbances.push_back({0.1, 0.2, Eigen::Vector3d(50, -20, 0), Eigen::Vector3d::Zero()});
  Emulator e(robot, w, o);
  for (int k = 0; k < 400; ++k) e.stepPeriod();
  Eigen::VectorXd q, u;
  e.world().getState(q, u);
  model::Data data(robot.model);
  model::crba(robot.model, data, q);
  const Eigen::Vector3d momentum = robot.model.total_mass * data.J_CoM * u;
  EXPECT_LT((momentum - Eigen::Vector3d(50 * 0.2, -20 * 0.2, 0)).norm(), 0.02);
}

// Floating still (no gravity, no contact, no torque) the true rate is zero: the samples are the
// configured bias plus white noise of the configured deviation.
TEST(EmulatorWorld, ImuBiasAndNoiseShowInTheSamples) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("m9"));
  EmulatorOptions o = options(9);
  WorldConfig w = flatWorld();
  w.gravity.setZero();
  w.start_position = {0, 0, 5.0};
  w.imu.gyro_bias = {0.01, -0.02, 0.005};
  w.imu.gyro_noise = 0.002;
  Running run(robot, w, o);
  test::LockstepClient client(robot, o.bus);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.model.nj);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(client.command(zero, zero, 0.0, 0.0, zero));
    sum += client.imu->omega_B;
    sq += client.imu->omega_B.cwiseProduct(client.imu->omega_B);
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sd = (sq / n - mean.cwiseProduct(mean)).cwiseSqrt();
  EXPECT_LT((mean - w.imu.gyro_bias).cwiseAbs().maxCoeff(), 0.0003);
  // 0.002 rad/s of noise and the protocol's 0.001 rad/s steps: √(0.002² + 0.001²/12).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sd[i], std::sqrt(0.002 * 0.002 + 1e-6 / 12), 0.0002);
}

// A badly set-up robot (config/worlds/badly_set_up.yaml), read through the config's motor map as
// the controller reads it: every joint's reading against the emulator's truth. Floating without
// gravity or contact, the drivers commanding only the torques below, so the joints move slowly.
TEST(EmulatorWorld, ABadlySetUpRobotReadsAsItsErrorsSay) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  const model::Model& m = robot.model;
  EmulatorOptions o = options(13);
  WorldConfig w = loadWorldConfig(test::sourceDir() + "/config/worlds/badly_set_up.yaml");
  w.gravity.setZero();
  w.start_position = {0, 0, 5.0};
  w.start_pose = sim::WorldConfig::StartPose::kStanding;
  auto j = [&](const char* name) { return m.jointIndex(name); };
  Running run(robot, w, o);
  test::LockstepClient client(robot, o.bus);
  client.enterMotorMode(0.05);  // one driver is missing: never all answer
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nj);
  tau[j("LH_KFE")] = 1.0;  // to a driver of another model
  tau[j("RF_KFE")] = 0.5;  // to a reversed one
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nj);
  double lh_kfe_integral = 0.0, lh_kfe_start = 0.0;
  int lh_haa_answers = 0, rf_hfe_answers = 0;
  for (int k = 0; k < 200; ++k) {
    client.command(zero, zero, 0.0, 0.0, tau, 0.05);
    if (k == 0) lh_kfe_start = client.q[j("LH_KFE")];
    if (k > 0) lh_kfe_integral += client.qd[j("LH_KFE")] * o.control_period;
    if (client.answered[j("LH_HAA")]) ++lh_haa_answers;
    if (client.answered[j("RF_HFE")]) ++rf_hfe_answers;
  }
  run.halt();
  Eigen::VectorXd q, u;
  run.emulator.world().getState(q, u);
  const Eigen::VectorXd truth = q.tail(m.nj), start = run.emulator.initialConfiguration().tail(m.nj);
  const Eigen::VectorXd error = client.q - truth;
  auto dir = [&](const char* name) { return static_cast<double>(robot.config.motors[j(name)].direction); };
  EXPECT_NEAR(error[j("LF_KFE")], 0.2, 2e-3);                // zero_error
  EXPECT_NEAR(error[j("LF_HFE")], 2 * M_PI / 10, 2e-3);      // one rotor turn of the pronk-d40's 10:1
  EXPECT_NEAR(client.q[j("RF_KFE")], -truth[j("RF_KFE")], 2e-3);  // reversed: reads −q ...
  EXPECT_LT(truth[j("RF_KFE")] - start[j("RF_KFE")], -0.01);       // ... and pushes against the command
  EXPECT_EQ(lh_haa_answers, 0);                               // missing
  EXPECT_EQ(rf_hfe_answers, 0);                               // answers to id 9, not its own
  // Another model (an AK70-10, v ±50 rad/s, for the config's pronk-d40, ±25): its position reads
  // right, its velocity at half scale.
  EXPECT_NEAR(error[j("LH_KFE")], 0.0, 2e-3);
  const double moved = client.q[j("LH_KFE")] - lh_kfe_start;
  ASSERT_GT(std::abs(moved), 0.05);
  EXPECT_NEAR(lh_kfe_integral / moved, 25.0 / 50.0, 0.05);
  // Powered up at an arbitrary angle: off by a constant within ±π.
  EXPECT_GT(std::abs(error[j("RH_HFE")]), 0.01);
  EXPECT_LT(std::abs(error[j("RH_HFE")]), M_PI);
  // Swapped ids: each joint's id answers with the other's angle, read with its own direction.
  EXPECT_NEAR(client.q[j("RH_HAA")], dir("RH_HAA") * dir("RH_KFE") * truth[j("RH_KFE")], 2e-3);
  EXPECT_NEAR(client.q[j("RH_KFE")], dir("RH_HAA") * dir("RH_KFE") * truth[j("RH_HAA")], 2e-3);
  // The other three joints read true.
  for (const char* ok : {"LF_HAA", "RF_HAA", "LH_HFE"}) EXPECT_NEAR(error[j(ok)], 0.0, 2e-3) << ok;
  EXPECT_EQ(client.malformed_replies, 0u);
  // The power-up angle comes from the setup's seed: the same seed, the same angle; another, another.
  const int rh_hfe = j("RH_HFE");
  const double offset = run.emulator.drivers()[rh_hfe].spec().zero_offset;
  for (const unsigned seed : {3u, 4u}) {
    WorldConfig again = w;
    again.setup.seed = seed;
    const Emulator e(robot, again, options(14));
    EXPECT_EQ(e.drivers()[rh_hfe].spec().zero_offset == offset, seed == 3u) << "seed " << seed;
  }
}

// Faults injected at run time over LCM.
TEST(Emulator, RunTimeFaultsOverLcm) {
  if (lcmUrl().empty()) GTEST_SKIP() << "no LCM here";
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  EmulatorOptions o;
  o.bus = test::testBus(10);
  o.lcm_url = lcmUrl();
  Running run(robot, flatWorld(), o);
  test::LockstepClient client(robot, o.bus);
  ASSERT_TRUE(client.enterMotorMode());
  ASSERT_TRUE(hold(client, robot, 20));
  lcm::LCM sender(lcmUrl());
  pronk_lcm::sim_command_t c{};
  c.action = "silence";
  c.joint = "LF_HFE";
  sender.publish("PRONK_SIM_COMMAND", &c);
  const int lf_hfe = robot.model.jointIndex("LF_HFE");
  int answered_late = 0;
  for (int k = 0; k < 100; ++k) {
    hold(client, robot, 1);
    if (k > 50 && client.answered[lf_hfe]) ++answered_late;
  }
  EXPECT_EQ(answered_late, 0);
  c.action = "revive";
  sender.publish("PRONK_SIM_COMMAND", &c);
  int answered_again = 0;
  for (int k = 0; k < 100; ++k) {
    hold(client, robot, 1);
    if (k > 50 && client.answered[lf_hfe]) ++answered_again;
  }
  EXPECT_GT(answered_again, 40);
  // A power cycle: LF_KFE, at −1.2 rad, 1.91 rotor turns of the pronk-d40's 10:1 from its zero,
  // comes back in rest mode reading the turn nearest the zero.
  const int lf_kfe = robot.model.jointIndex("LF_KFE");
  const double before = client.q[lf_kfe], turn = 2 * M_PI / 10;
  c.action = "power_cycle";
  c.joint = "LF_KFE";
  sender.publish("PRONK_SIM_COMMAND", &c);
  int k = 0;
  for (; k < 200 && std::abs(client.q[lf_kfe] - before) < 0.3; ++k) hold(client, robot, 1);
  ASSERT_LT(k, 200) << "the reading never jumped";
  run.halt();
  Eigen::VectorXd q, u;
  run.emulator.world().getState(q, u);
  EXPECT_NEAR(client.q[lf_kfe] - q[7 + lf_kfe], std::round(-before / turn) * turn, 2e-3);
  EXPECT_FALSE(run.emulator.drivers()[lf_kfe].enabled());
}

// Real time: physics runs on the wall clock and each frame gets its reply without a SYNC.
TEST(Emulator, RealTimeModeRepliesToEachFrame) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("m9"));
  EmulatorOptions o = options(11);
  o.lockstep = false;
  Running run(robot, flatWorld(), o);
  auto bus = can::openBus(can::busSpec(o.bus, 0));
  can::CanFrame reply;
  int replies = 0;
  for (int k = 0; k < 20; ++k) {
    bus->send(can::mit::specialFrame(can::mit::Special::kEnterMotorMode, 2));
    if (bus->receive(reply, can::monotonicNs() + 1000000000) && reply.data[0] == 2) ++replies;
  }
  run.halt();
  EXPECT_EQ(replies, 20);
  EXPECT_GT(run.emulator.time(), 0.0);
}

// The emulator as its own process, driven over the bus: what the HIL tests do.
TEST(Emulator, SeparateProcessInLockstep) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("m9"));
  const std::string bus = test::testBus(7);
  test::ChildProcess emulator({test::helperPath("../tools/pronk-emulator"), test::robotConfigPath("m9"), "--bus", bus,
                               "--lcm", "none", "--idle-timeout", "30"});
  ASSERT_EQ(emulator.readLine(30).rfind("pronk-emulator: ready", 0), 0u);
  test::LockstepClient client(robot, bus);
  ASSERT_TRUE(client.enterMotorMode(30));
  ASSERT_TRUE(hold(client, robot, 500));
  EXPECT_NEAR(client.q[2], robot.config.nominal_joints[2], 0.1);  // PD sag under the load
  EXPECT_EQ(emulator.stop(), 0);
}

}  // namespace
}  // namespace pronk::sim
