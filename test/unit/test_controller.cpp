// The controller's tick without an emulator: a fake hardware interface (a robot held in one
// posture, every driver answering unless told not to) and a fake plan source (plans made by the
// real planner, handed out as the planner thread would). Modes, transitions and what each mode
// writes, checked against closed forms.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/min_jerk.hpp"
#include "core/model/algorithms.hpp"
#include "core/planning/gait.hpp"
#include "core/planning/planner.hpp"
#include "core/runtime/controller.hpp"
#include "core/runtime/modes.hpp"
#include "core/runtime/rt_check.hpp"
#include "test/support/random_robot.hpp"
#include "test/support/robot_variants.hpp"

namespace pronk::runtime {
namespace {

class FakeHardware final : public HardwareInterface {
 public:
  explicit FakeHardware(const model::Robot& robot) : r_(standingStill(robot)) {
    for (int k = 0; k < robot.model.nj; ++k)
      effort.push_back(robot.config.joint_limits[static_cast<std::size_t>(k)].effort);
  }
  bool read(std::int64_t) override {
    bool all = true;
    for (std::size_t k = 0; k < r_.answered.size(); ++k) {
      r_.answered[k] = static_cast<int>(k) == silent ? 0 : 1;
      r_.missed[k] = r_.answered[k] ? 0 : r_.missed[k] + 1;
      all = all && r_.answered[k];
    }
    r_.imu_fresh = true;
    r_.foreign_commands = foreign;
    r_.foreign_joint = foreign > 0 ? 2 : -1;
    ++stats_.periods;
    return all;
  }
  void sendSpecial(can::mit::Special s) override { specials.push_back(s); }
  // A driver in motor mode answers with the torque its command asks at the state it is held in;
  // one in rest mode (`resting`) with none.
  void write(const std::vector<JointCommand>& c) override {
    commands = c;
    ++writes;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      const double tau = c[k].kp * (c[k].q_des - r_.q[i]) + c[k].kd * (c[k].qd_des - r_.qd[i]) + c[k].tau_ff;
      r_.tau[i] = static_cast<int>(k) == resting ? 0.0 : std::clamp(tau, -effort[k], effort[k]);
    }
  }
  void closePeriod() override {}
  const JointReadings& readings() const override { return r_; }
  const IoStats& stats() const override { return stats_; }

  JointReadings r_;
  IoStats stats_;
  int silent = -1;
  int resting = -1;  // a driver in rest mode: it answers, with no torque
  int foreign = 0;   // command frames from another master, each period
  std::vector<double> effort;
  std::vector<can::mit::Special> specials;
  std::vector<JointCommand> commands;
  int writes = 0;
};

// Plans from the real planner, one per submission, with the state and time submitted.
class FakePlans final : public planning::PlanSource {
 public:
  explicit FakePlans(const model::Robot& robot) : planner(robot) {}
  void submit(const planning::PlannerInput& in) override {
    inputs.push_back(in);
    planning::Plan next;
    planner.plan(in, have ? &plan : nullptr, next);
    if (next.valid) {
      next.t0 = in.time;
      plan = next;
      have = true;
    }
  }
  const planning::Plan* latest() override { return have ? &plan : nullptr; }

  planning::Planner planner;
  planning::Plan plan;
  bool have = false;
  std::vector<planning::PlannerInput> inputs;
};

struct Rig {
  explicit Rig(const std::string& name = "a30", bool with_planner = false, double torque_scale = 1.0)
      : robot(model::loadRobot(test::robotConfigPath(name))),
        gaits(planning::loadGaits(test::sourceDir() + "/config/gaits.yaml", robot.config)),
        hw(robot),
        plans(robot),
        controller(robot, hw, options(torque_scale), &gaits, with_planner ? &plans : nullptr) {
    std::string why;
    EXPECT_TRUE(controller.bringUp(1.0, why)) << why;
  }
  static ControllerOptions options(double torque_scale = 1.0) {
    ControllerOptions o;
    o.stand_up_time = 0.2;
    o.torque_scale = torque_scale;
    return o;
  }
  void tick() {
    controller.tick(now, 0);
    now += 0.001;
  }
  void command(CommandMode mode, double vx = 0.0, int gait = -1) {
    OperatorCommand c;
    c.mode = mode;
    c.v_x = vx;
    c.gait = gait;
    controller.command(c, now);
  }
  Mode mode() const { return controller.safety().mode(); }

  model::Robot robot;
  planning::GaitLibrary gaits;
  FakeHardware hw;
  FakePlans plans;
  Controller controller;
  double now = 0.001;
};

// The robot config's gains reach the controller and the planner that pronk-controller builds.
TEST(Controller, TheRobotConfigsGainsAreTheOptions) {
  const std::string path = test::writeA30Variant({}, "options",
                                                "{swing_height: 0.07, stand_up_time: 1.5, contact_force: 25, "
                                                "base_kp: [90, 91, 140], orientation_kd: [20, 21, 15], swing_kp: 500, "
                                                "swing_kd: 40, friction: 0.5}");
  const model::Robot robot = model::loadRobot(path);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  const ControllerOptions o = ControllerOptions::forRobot(robot);
  EXPECT_EQ(o.stand_up_time, 1.5);
  EXPECT_EQ(o.contact_force, 25.0);
  EXPECT_EQ(o.wbc.base_kp, Eigen::Vector3d(90, 91, 140));
  EXPECT_EQ(o.wbc.base_kd, model::RobotGains{}.base_kd);
  EXPECT_EQ(o.wbc.orientation_kd, Eigen::Vector3d(20, 21, 15));
  EXPECT_EQ(o.wbc.swing_kp, 500.0);
  EXPECT_EQ(o.wbc.swing_kd, 40.0);
  EXPECT_EQ(o.wbc.friction, 0.5);
  EXPECT_EQ(planning::PlannerConfig::forRobot(robot).swing_height, 0.07);
}

TEST(Controller, PassiveWritesZeroCommandsEveryPeriod) {
  Rig rig;
  const int before = rig.hw.writes;
  for (int k = 0; k < 10; ++k) rig.tick();
  EXPECT_EQ(rig.hw.writes - before, 10);
  EXPECT_EQ(rig.mode(), Mode::kPassive);
  for (const JointCommand& c : rig.hw.commands) {
    EXPECT_EQ(c.kp, 0.0);
    EXPECT_EQ(c.kd, 0.0);
    EXPECT_EQ(c.tau_ff, 0.0);
  }
}

// STAND_UP follows q(s) = q0 + b(s) (q_nominal − q0), b the minimum-jerk blend, from where the
// joints were when it started, with the weight as feed-forward; then STAND.
TEST(Controller, TheStandUpFollowsTheMinimumJerkPathFromWhereTheJointsWere) {
  Rig rig;
  Eigen::VectorXd q0 = rig.robot.config.nominal_joints;
  q0.array() += 0.3;
  rig.hw.r_.q = q0;
  rig.tick();
  rig.command(CommandMode::kStand);
  rig.tick();  // enters STAND_UP at this tick's time
  ASSERT_EQ(rig.mode(), Mode::kStandUp);
  const double t_start = rig.now - 0.001;
  for (int k = 0; k < 100; ++k) rig.tick();  // halfway through 0.2 s
  const double s = (rig.now - 0.001 - t_start) / 0.2;
  const double b = minJerk(s).q;
  for (int j = 0; j < rig.robot.model.nj; ++j) {
    const double want = q0[j] + b * (rig.robot.config.nominal_joints[j] - q0[j]);
    EXPECT_NEAR(rig.hw.commands[static_cast<std::size_t>(j)].q_des, want, 1e-12) << j;
    EXPECT_GT(rig.hw.commands[static_cast<std::size_t>(j)].kp, 0.0);
  }
  // The feed-forward carries the weight: the knees push (a leg's torques are not all zero).
  double sum = 0.0;
  for (const JointCommand& c : rig.hw.commands) sum += std::abs(c.tau_ff);
  EXPECT_GT(sum, 1.0);
  for (int k = 0; k < 150; ++k) rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kStand);
  EXPECT_EQ(rig.controller.safety().transition(0).reason, std::string("stand-up done"));
}

// The torque scale of a first stand-up: the same stand-up and stand as at full torque, every
// command's law (kp, kd, τ_ff) times the scale; DAMPING's damping whole.
TEST(Controller, TheTorqueScaleScalesEveryStandingCommandAndNotTheDamping) {
  Rig full, scaled("a30", false, 0.4);
  for (Rig* r : {&full, &scaled}) {
    r->hw.r_.q = r->robot.config.nominal_joints;
    r->tick();
    r->command(CommandMode::kStand);
  }
  for (int k = 0; k < 300; ++k) {  // the stand-up (0.2 s) and into STAND
    full.tick();
    scaled.tick();
    if (k != 100 && k != 299) continue;
    ASSERT_EQ(full.mode(), scaled.mode());
    ASSERT_EQ(scaled.mode(), k == 100 ? Mode::kStandUp : Mode::kStand);
    for (std::size_t j = 0; j < full.hw.commands.size(); ++j) {
      const JointCommand &a = full.hw.commands[j], &b = scaled.hw.commands[j];
      EXPECT_NEAR(b.kp, 0.4 * a.kp, 1e-9 * a.kp) << j;
      EXPECT_NEAR(b.kd, 0.4 * a.kd, 1e-9 * a.kd) << j;
      EXPECT_NEAR(b.tau_ff, 0.4 * a.tau_ff, 1e-9 * std::abs(a.tau_ff) + 1e-12) << j;
      EXPECT_EQ(b.q_des, a.q_des) << j;
    }
  }
  EXPECT_GT(full.hw.commands[2].kp, 0.0);
  for (Rig* r : {&full, &scaled}) {
    OperatorCommand stop;
    stop.estop = true;
    r->controller.command(stop, r->now);
    r->tick();
    ASSERT_EQ(r->mode(), Mode::kEStop);
  }
  for (std::size_t j = 0; j < full.hw.commands.size(); ++j) {
    EXPECT_GT(scaled.hw.commands[j].kd, 0.0);
    EXPECT_EQ(scaled.hw.commands[j].kd, full.hw.commands[j].kd) << j;
  }
  EXPECT_THROW(Rig("a30", false, 0.0), std::invalid_argument);
}

// STAND on a slope holds the base tilted to the plane through the feet, the planner's way, with
// the friction pyramids about its normal; feet on no one plane (one down a step) give level.
TEST(Controller, AStandOnASlopeTiltsTheBaseAndThePyramidsToTheFeet) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  BodyTracking body(robot, wbc::WbcGains{}, 10.0, 1.0);
  StandMode stand(robot, body);
  estimation::BaseEstimate estimate;
  estimate.p_WB = Eigen::Vector3d(0.1, 0.2, 0.5);
  RobotState s;
  s.estimate = &estimate;
  const double yaw = 0.4;
  s.q_WB_imu = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()));
  const Eigen::Vector2d g(0.25, -0.1);  // 14° up ahead, 6° down to the left
  const std::array<Eigen::Vector2d, 4> xy{Eigen::Vector2d(0.4, 0.35), Eigen::Vector2d(0.5, 0.0),
                                          Eigen::Vector2d(-0.2, 0.3), Eigen::Vector2d(-0.1, -0.05)};
  for (int f = 0; f < 4; ++f)
    s.p_WF[f] = model::footCentre(robot.config, Eigen::Vector3d(xy[f].x(), xy[f].y(), 0.03 + g.dot(xy[f])));
  stand.enter(s);
  const wbc::WbcReference& ref = body.reference();
  const Eigen::Vector3d n = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
  EXPECT_LT((ref.terrain_normal - n).norm(), 1e-5);  // the plane fit's ridge of 1 mm²
  const Eigen::Matrix3d R = ref.q_WB.toRotationMatrix();
  EXPECT_LT((R.col(2) - n).norm(), 1e-5);
  EXPECT_NEAR(R.col(0).dot(Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0)), 0.0, 1e-9) << "x along the heading";
  EXPECT_NEAR(ref.yaw, yaw, 1e-9);
  double mean = 0.0;
  for (int f = 0; f < 4; ++f) mean += (0.03 + g.dot(xy[f])) / 4;
  EXPECT_NEAR(ref.p_WB.z(), mean + robot.config.nominal_base_height, 1e-9);
  EXPECT_LT((ref.p_WB.head<2>() - estimate.p_WB.head<2>()).norm(), 1e-12);

  s.p_WF[0].z() -= 0.1;  // down a step
  stand.enter(s);
  EXPECT_LT((body.reference().terrain_normal - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((body.reference().q_WB.toRotationMatrix() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(),
            1e-12);
}

TEST(Controller, AMotorSilentForEightPeriodsIsAFaultWithItsJoint) {
  Rig rig;
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 5; ++k) rig.tick();
  ASSERT_EQ(rig.mode(), Mode::kStandUp);
  rig.hw.silent = 4;
  for (int k = 0; k < 7; ++k) rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kStandUp);  // K = 8 periods
  rig.tick();
  ASSERT_EQ(rig.mode(), Mode::kDamping);
  EXPECT_EQ(rig.controller.safety().transition(0).detail, 4);
  for (const JointCommand& c : rig.hw.commands) {
    EXPECT_EQ(c.kp, 0.0);
    EXPECT_GT(c.kd, 0.0);
  }
}

// A tick later than the drivers' watchdog allows (they went limp): DAMPING, and motor mode is
// asked for again in that same period, before its commands.
TEST(Controller, AStalledLoopDampsAndReArmsTheDrivers) {
  Rig rig;
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 5; ++k) rig.tick();
  rig.hw.specials.clear();
  rig.now += 0.2;
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kDamping);
  ASSERT_EQ(rig.hw.specials.size(), 1u);
  EXPECT_EQ(rig.hw.specials[0], can::mit::Special::kEnterMotorMode);
}

// LOCOMOTION: the state goes to the planner once every re-plan interval, and the WBC's base
// reference is the plan's CoM minus the base-to-CoM offset (the plan entered within two periods
// of where its CoM is nearest the estimate).
TEST(Controller, AWalkSubmitsEveryReplanIntervalAndTracksThePlansCom) {
  Rig rig("a30", true);
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 600; ++k) rig.tick();  // the stand-up, and the stand settled
  ASSERT_EQ(rig.mode(), Mode::kStand);
  const int trot = static_cast<int>(rig.gaits.find("trot") - rig.gaits.gaits.data());
  rig.command(CommandMode::kWalk, 0.3, trot);
  for (int k = 0; k < 200; ++k) {
    if (k % 100 == 0) rig.command(CommandMode::kKeep, 0.3, trot);  // within the command timeout
    rig.tick();
  }
  ASSERT_EQ(rig.mode(), Mode::kLocomotion);
  ASSERT_EQ(rig.plans.inputs.size(), 4u);  // at 0, 50, 100 and 150 ms of the walk
  for (std::size_t i = 1; i < rig.plans.inputs.size(); ++i)
    EXPECT_NEAR(rig.plans.inputs[i].time - rig.plans.inputs[i - 1].time, 0.05, 1e-9);
  ASSERT_TRUE(rig.plans.have);
  const planning::Plan& p = rig.plans.plan;
  const TickRecord& rec = rig.controller.record();
  const double t = rec.time - p.t0;
  // The base reference puts the CoM on the plan, read at the time the plan was made for.
  const Eigen::Vector3d p_BC = planning::nominalComOffset(rig.robot);
  const Eigen::Vector3d p_ref(rec.p_ref[0], rec.p_ref[1], rec.p_ref[2]);
  EXPECT_LT((p_ref - (p.com.at(t).p - p.baseOrientation(t) * p_BC)).norm(), 1e-12);
  EXPECT_EQ(rec.gait, trot);
  EXPECT_GE(rec.plan_age, 0.0);
  EXPECT_LE(rec.plan_age, 0.05 + 1e-9);
}

// A walk lasts until the operator says stand: when its commands stop, the motion falls to zero
// after the command timeout and the robot walks on the spot (still trotting, planning with zero
// velocity), and the next command moves it again.
TEST(Controller, ACommandTimeoutZeroesTheMotionAndTheWalkGoesOn) {
  Rig rig("a30", true);
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 600; ++k) rig.tick();  // the stand-up, and the stand settled
  const int trot = static_cast<int>(rig.gaits.find("trot") - rig.gaits.gaits.data());
  rig.command(CommandMode::kWalk, 0.3, trot);
  for (int k = 0; k < 1000; ++k) {
    if (k % 100 == 0) rig.command(CommandMode::kKeep, 0.3, trot);
    rig.tick();
  }
  EXPECT_FALSE(rig.controller.record().motion_timed_out) << "within the timeout";
  EXPECT_EQ(rig.controller.record().command[0], 0.3);
  for (int k = 0; k < 350; ++k) rig.tick();
  EXPECT_FALSE(rig.controller.record().motion_timed_out) << "0.45 s after the last command";
  for (int k = 0; k < 100; ++k) rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kLocomotion);
  EXPECT_TRUE(rig.controller.record().motion_timed_out) << "0.55 s after";
  EXPECT_EQ(rig.controller.record().command[0], 0.0);
  EXPECT_EQ(rig.controller.record().gait, trot) << "on the spot, in the same gait";
  for (int k = 0; k < 1000; ++k) rig.tick();
  EXPECT_GT(rig.plans.inputs.back().time, rig.now - 0.06);  // still submitting
  for (int k = 0; k < 500; ++k) {
    if (k % 100 == 0) rig.command(CommandMode::kKeep, 0.3);
    rig.tick();
  }
  EXPECT_FALSE(rig.controller.record().motion_timed_out);
  EXPECT_EQ(rig.controller.record().command[0], 0.3) << "moving again";
  rig.command(CommandMode::kStand);
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kStand);
}

// A walk with no gait named runs the default one (ControllerOptions::default_gait), and a default
// that is not in the library is refused at construction.
TEST(Controller, AWalkWithNoGaitNamedRunsTheDefaultGait) {
  Rig rig("a30", true);
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 600; ++k) rig.tick();  // the stand-up, and the stand settled
  rig.command(CommandMode::kWalk);
  for (int k = 0; k < 400; ++k) rig.tick();
  ASSERT_EQ(rig.mode(), Mode::kLocomotion);
  EXPECT_EQ(rig.controller.record().gait, static_cast<int>(rig.gaits.find("trot") - rig.gaits.gaits.data()));
  ControllerOptions o = Rig::options();
  o.default_gait = "moonwalk";
  EXPECT_THROW(Controller(rig.robot, rig.hw, o, &rig.gaits, &rig.plans), std::invalid_argument);
}

// An operator's stand waits for the robot to come to rest (refused, naming the fastest joint);
// the start-up stand of a harness (pronk-controller --stand) goes at once.
TEST(Controller, AStandWaitsForTheJointsToComeToRestExceptAtStart) {
  Rig rig;
  rig.hw.r_.qd.setZero();
  rig.hw.r_.qd[5] = 8.0;
  rig.tick();
  rig.command(CommandMode::kStand);
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kPassive);
  EXPECT_STREQ(rig.controller.safety().refusal().reason, kRefusalStillMoving);
  EXPECT_EQ(rig.controller.safety().refusal().detail, 5);
  rig.controller.standAtStart();
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kStandUp);
  EXPECT_EQ(rig.controller.safety().transition(0).reason, std::string("operator: stand"));
}

// Frames from another master reach the supervisor through the readings: DAMPING, naming the joint.
TEST(Controller, AnotherMasterOnTheBusDampsTheRobot) {
  Rig rig;
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 5; ++k) rig.tick();
  ASSERT_EQ(rig.mode(), Mode::kStandUp);
  rig.hw.foreign = 1;
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kDamping);
  EXPECT_EQ(rig.controller.safety().transition(0).reason, std::string("foreign command frames on the bus"));
  EXPECT_EQ(rig.controller.safety().transition(0).detail, 2);
}

// A driver that drops to rest mode while the robot stands answers with no torque: DAMPING within a
// few periods, naming it; every driver is asked back into motor mode in DAMPING (the damping must
// act), and a reset and a stand bring the robot up again without a restart.
TEST(Controller, ADriverOutOfMotorModeIsFoundAndTheRobotComesBack) {
  Rig rig;
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 600; ++k) rig.tick();  // the stand-up, and the stand settled
  ASSERT_EQ(rig.mode(), Mode::kStand);
  const int knee = rig.robot.model.jointIndex("LF_KFE");
  rig.hw.resting = knee;
  int periods = 0;
  while (rig.mode() == Mode::kStand && periods < 50) {
    rig.tick();
    ++periods;
  }
  ASSERT_EQ(rig.mode(), Mode::kDamping);
  EXPECT_LE(periods, 6);
  EXPECT_EQ(rig.controller.safety().transition(0).reason, std::string("driver out of motor mode"));
  EXPECT_EQ(rig.controller.safety().transition(0).detail, knee);
  EXPECT_FALSE(rig.hw.specials.empty());
  EXPECT_EQ(rig.hw.specials.back(), can::mit::Special::kEnterMotorMode);
  // The driver is back in motor mode (re-armed): reset, stand.
  rig.hw.resting = -1;
  rig.command(CommandMode::kReset);
  rig.tick();
  ASSERT_EQ(rig.mode(), Mode::kPassive);
  const std::size_t before = rig.hw.specials.size();
  rig.command(CommandMode::kStand);
  rig.tick();
  ASSERT_EQ(rig.mode(), Mode::kStandUp);
  EXPECT_EQ(rig.hw.specials.size(), before + 1);  // asked into motor mode as the stand-up starts
  for (int k = 0; k < 600; ++k) rig.tick();       // the stand-up, and the stand settled
  EXPECT_EQ(rig.mode(), Mode::kStand);
}

// PASSIVE asks every driver into motor mode every half second (a no-op for one already in it),
// so a driver that reset is armed again before the operator stands the robot up.
TEST(Controller, PassiveReArmsTheDriversEveryHalfSecond) {
  Rig rig;
  rig.hw.specials.clear();
  for (int k = 0; k < 1200; ++k) rig.tick();
  EXPECT_GE(rig.hw.specials.size(), 2u);
  EXPECT_LE(rig.hw.specials.size(), 3u);
}

// A reading that jumps further than the joint can move in a period (0.5 rad: a garbled or
// misrouted reply, a slipped encoder) is a fault, naming the joint; normal motion is not.
TEST(Controller, AnImplausibleJointReadingDampsTheRobot) {
  Rig rig;
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 300; ++k) {
    rig.hw.r_.q[5] += 0.003;  // 3 rad/s: fast, but possible
    rig.tick();
  }
  ASSERT_EQ(rig.mode(), Mode::kStand);
  rig.hw.r_.q[7] += 0.5;
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kDamping);
  EXPECT_EQ(rig.controller.safety().transition(0).reason, std::string("implausible joint reading"));
  EXPECT_EQ(rig.controller.safety().transition(0).detail, 7);
}

// What the controller asks of a driver, the driver can take: every gain it writes, in every mode,
// is inside the joint's actuator range (the encoder would clamp it silently otherwise; the
// damping gain used to be 13.3 against the a30's 0..10 and 5.7 against the m9's 0..5), and an
// explicit gain beyond a range is refused at construction, naming the joint.
TEST(Controller, NeverAsksAGainItsActuatorsCannotTake) {
  for (const char* name : {"a30", "m9"}) {
    Rig rig(name);
    double kd_max_seen = 0.0;
    auto check = [&] {
      for (std::size_t k = 0; k < rig.hw.commands.size(); ++k) {
        const can::mit::ActuatorRanges& a = *can::mit::findActuator(rig.robot.config.motors[k].model);
        const JointCommand& c = rig.hw.commands[k];
        ASSERT_TRUE(c.kp >= a.kp.min && c.kp <= a.kp.max) << name << " joint " << k << " kp " << c.kp;
        ASSERT_TRUE(c.kd >= a.kd.min && c.kd <= a.kd.max) << name << " joint " << k << " kd " << c.kd;
        kd_max_seen = std::max(kd_max_seen, c.kd);
      }
    };
    rig.tick();
    rig.command(CommandMode::kStand);
    for (int k = 0; k < 400; ++k) {
      rig.tick();
      check();
    }
    EXPECT_EQ(rig.mode(), Mode::kStand) << name;
    OperatorCommand stop;
    stop.estop = true;
    rig.controller.command(stop, rig.now);
    for (int k = 0; k < 20; ++k) {
      rig.tick();
      check();
    }
    EXPECT_EQ(rig.mode(), Mode::kEStop) << name;
    // Damping at the top of the tightest range: the default's kp / 10 lies beyond it.
    EXPECT_DOUBLE_EQ(rig.hw.commands[0].kd, std::string(name) == "a30" ? 10.0 : 5.0) << name;
  }
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  FakeHardware hw(robot);
  ControllerOptions o = Rig::options();
  o.damping_kd = 20.0;
  try {
    Controller c(robot, hw, o);
    ADD_FAILURE() << "a damping gain of 20 against a kd range of 0..10 was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the damping gain (kp 0, kd 20) is beyond LF_HAA's actuator pronk-d40"),
              std::string::npos)
        << e.what();
  }
  o = Rig::options();
  o.locomotion.swing_joint_kp = 20.0;  // 800 N·m/rad on a 40 N·m joint
  EXPECT_THROW(Controller(robot, hw, o), std::invalid_argument);
}

// One model pass per tick, shared by every stage: the placements the contacts and the estimator
// read, moved to the estimated base and completed at u, are what a whole pass at the tick's
// (q, u) gives, and the feet in the state are that pass's.
TEST(Controller, OneModelPassPerTickEqualsAWholePassAtTheEstimate) {
  Rig rig;
  rig.tick();
  rig.command(CommandMode::kStand);
  for (int k = 0; k < 300; ++k) {
    rig.hw.r_.q[2] += 0.0002 * std::sin(0.05 * k);  // some joint motion, so u is not zero
    rig.hw.r_.qd[2] = 0.01 * std::cos(0.05 * k);
    rig.tick();
  }
  ASSERT_EQ(rig.mode(), Mode::kStand);
  const RobotState& s = rig.controller.state();
  ASSERT_NE(s.kin, nullptr);
  EXPECT_GT(s.u.tail(rig.robot.model.nj).norm(), 1e-4);
  model::Data whole(rig.robot.model);
  model::computeAll(rig.robot.model, whole, s.q, s.u);
  const model::Data& d = *s.kin;
  EXPECT_LT((d.p_WA - s.q.head<3>()).norm(), 1e-15);
  for (int f = 0; f < model::kLegs; ++f) {
    const int frame = rig.robot.config.legs[f].foot_frame;
    EXPECT_LT((d.p_WF[frame] - whole.p_WF[frame]).norm(), 1e-12);
    EXPECT_LT((s.p_WF[f] - whole.p_WF[frame]).norm(), 1e-12);
    EXPECT_LT((model::frameDrift(rig.robot.model, d, frame) - model::frameDrift(rig.robot.model, whole, frame)).norm(),
              1e-10);
  }
  EXPECT_LT((d.M - whole.M).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((d.h - whole.h).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((d.p_WCoM - whole.p_WCoM).norm(), 1e-12);
}

}  // namespace
}  // namespace pronk::runtime
