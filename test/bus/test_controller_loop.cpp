// The controller's periodic path in one process with the emulator in a thread beside it, over
// the userspace bus in lockstep (in a network namespace of its own): after start-up a tick
// allocates nothing, in every mode it passes through (the allocation counter is per thread, so
// the emulator's thread does not count). And a tick with a silent driver still completes.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/planning/planner_thread.hpp"
#include "core/runtime/controller.hpp"
#include "core/runtime/robot_io.hpp"
#include "firmware_if/can_bus.hpp"
#include "sim/emulator.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/emulator_thread.hpp"
#include "test/support/random_robot.hpp"
#include "test/support/robot_variants.hpp"

namespace pronk::runtime {
namespace {

// The in-process emulator on `bus`, without LCM.
struct Emulated : test::EmulatorThread {
  Emulated(const model::Robot& robot, const sim::WorldConfig& world, const std::string& bus)
      : EmulatorThread(robot, world, opts(bus)) {}
  static sim::EmulatorOptions opts(const std::string& bus) {
    sim::EmulatorOptions o;
    o.bus = bus;
    o.lcm_url = "";
    return o;
  }
};

// A robot lying in the emulator on flat ground, its controller brought up and told to stand.
struct StandingUp {
  StandingUp(const std::string& config, int port)
      : robot(model::loadRobot(config)),
        bus("udp:239.74.163.2:" + std::to_string(port)),
        emu(robot, sim::loadWorldConfig(test::sourceDir() + "/config/worlds/flat_lying.yaml"), bus),
        io(robot, bus, true),
        c(robot, io, options()) {
    std::string why;
    EXPECT_TRUE(c.bringUp(10.0, why)) << why;
    OperatorCommand stand;
    stand.mode = CommandMode::kStand;
    c.command(stand, 0.0);
  }
  static ControllerOptions options() {
    ControllerOptions opt;
    opt.stand_up_time = 1.0;
    return opt;
  }
  void tick(int k) { c.tick(k * 0.001, can::monotonicNs() + 2000000000); }

  model::Robot robot;
  std::string bus;
  Emulated emu;
  RobotIo io;
  Controller c;
};

TEST(ControllerLoop, ATickAllocatesNothingAfterStartUp) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  StandingUp rig(test::robotConfigPath("a30"), 23800);
  Controller& c = rig.c;
  auto tick = [&](int k) { rig.tick(k); };
  // Warm-up: the first ticks of each mode may size what they use.
  int k = 1;
  for (; k < 50; ++k) tick(k);
  std::size_t allocations = 0;
  bool saw_stand_up = false, saw_stand = false;
  for (; k < 2500; ++k) {
    test::AllocationScope scope;
    tick(k);
    allocations += scope.count();
    saw_stand_up |= c.record().mode == Mode::kStandUp;
    saw_stand |= c.record().mode == Mode::kStand;
  }
  EXPECT_TRUE(saw_stand_up && saw_stand) << modeName(c.record().mode);
  EXPECT_EQ(allocations, 0u);
  // Into DAMPING (an operator e-stop) and on: still nothing.
  c.estop();
  allocations = 0;
  for (int i = 0; i < 200; ++i, ++k) {
    test::AllocationScope scope;
    tick(k);
    allocations += scope.count();
  }
  EXPECT_EQ(c.record().mode, Mode::kEStop);
  EXPECT_EQ(allocations, 0u);
}

// A URDF whose foot frames sit 2.5 cm above the foot spheres' centres (as published ANYmal
// descriptions put them at the sole) and a config with its maker's leg names, listed out of role
// order: the same robot stands up from lying to the same height as the bundled a30, and the
// estimate agrees with the emulator's truth (with the link frames taken as the feet it stood
// 2.5 cm low).
TEST(ControllerLoop, ARobotWhoseFootFramesAreNotTheSpheresCentresStandsAtItsHeight) {
  struct Stood {
    double true_z, estimated_z;
  };
  auto standUp = [](const std::string& config, int port) {
    StandingUp rig(config, port);
    for (int k = 1; k < 2500; ++k) rig.tick(k);
    EXPECT_EQ(rig.c.record().mode, Mode::kStand);
    const double estimated = rig.c.estimator().estimate().p_WB.z();
    rig.emu.halt();
    Eigen::VectorXd q(rig.robot.model.nq), u(rig.robot.model.nu);
    rig.emu.emulator.world().getState(q, u);
    return Stood{q[2], estimated};
  };
  const Stood a30 = standUp(test::robotConfigPath("a30"), 23810);
  const std::string variant = test::writeA30Variant({true, false, true}, "stand");
  const Stood other = standUp(variant, 23812);
  std::filesystem::remove_all(std::filesystem::path(variant).parent_path());
  EXPECT_NEAR(a30.true_z, model::loadRobot(test::robotConfigPath("a30")).config.nominal_base_height, 0.01);
  EXPECT_NEAR(other.true_z, a30.true_z, 0.002);
  EXPECT_NEAR(other.estimated_z, other.true_z, 0.005);
  EXPECT_NEAR(a30.estimated_z, a30.true_z, 0.005);
}

// Hind knees that bend forward (knees in, as on ANYmal): the robot lies with every knee folded
// its own way, level, and stands up without tipping (with the knees all folded toward their
// lower limits its hind legs lay straight: 0.59 rad nose-down, and it never reached STAND).
TEST(ControllerLoop, AKneesInRobotLiesLevelAndStandsUpWithoutTipping) {
  test::A30Variant v;
  v.knees_in = true;
  const std::string path = test::writeA30Variant(v, "knees_in_stand");
  StandingUp rig(path, 23814);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  double worst_tilt = 0.0;
  for (int k = 1; k < 2500; ++k) {
    rig.tick(k);
    const Eigen::Vector3d z = rig.c.estimator().estimate().q_WB * Eigen::Vector3d::UnitZ();
    worst_tilt = std::max(worst_tilt, std::acos(std::clamp(z.z(), -1.0, 1.0)));
  }
  EXPECT_EQ(rig.c.record().mode, Mode::kStand);
  EXPECT_LT(worst_tilt, 0.05);
  rig.emu.halt();
  Eigen::VectorXd q(rig.robot.model.nq), u(rig.robot.model.nu);
  rig.emu.emulator.world().getState(q, u);
  EXPECT_NEAR(q[2], rig.robot.config.nominal_base_height, 0.01);
}

// Walking: a trot commanded after the stand-up. The ticks allocate nothing (the planner runs
// between them, as pronk-controller runs it in lockstep, and is not counted), the robot moves
// forward as asked, and every tick tracks a plan no older than two re-plan intervals.
TEST(ControllerLoop, TrottingTicksAllocateNothingAndTheRobotGoesWhereItIsSent) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  const planning::GaitLibrary gaits = planning::loadGaits(test::sourceDir() + "/config/gaits.yaml");
  planning::Planner planner(robot);
  planning::PlannerThread thread(planner, 0.001);
  sim::WorldConfig world = sim::flatWorld();
  const std::string bus = "udp:239.74.163.2:43820";
  Emulated emu(robot, world, bus);
  RobotIo io(robot, bus, true);
  ControllerOptions opt;
  opt.stand_up_time = 1.0;
  Controller c(robot, io, opt, &gaits, &thread);
  std::string why;
  ASSERT_TRUE(c.bringUp(10.0, why)) << why;
  OperatorCommand cmd;
  cmd.mode = CommandMode::kStand;
  c.command(cmd, 0.0);
  int k = 1;
  auto tick = [&] {
    c.tick(k * 0.001, can::monotonicNs() + 2000000000);
    thread.step();
    ++k;
  };
  for (; k < 1300;) tick();
  ASSERT_EQ(c.record().mode, Mode::kStand);
  cmd.mode = CommandMode::kWalk;
  cmd.v_x = 0.3;
  for (int g = 0; g < static_cast<int>(gaits.gaits.size()); ++g)
    if (gaits.gaits[static_cast<std::size_t>(g)].name == "trot") cmd.gait = g;
  ASSERT_GE(cmd.gait, 0);
  c.command(cmd, k * 0.001);
  cmd.mode = CommandMode::kKeep;
  // Warm-up: the walk's first plan and first swings.
  for (; k < 2300;) {
    if (k % 100 == 0) c.command(cmd, k * 0.001);
    tick();
  }
  const double x0 = c.estimator().estimate().p_WB.x();
  std::size_t allocations = 0;
  double oldest = 0.0;
  bool swung = false;
  for (; k < 5300;) {
    if (k % 100 == 0) c.command(cmd, k * 0.001);
    {
      test::AllocationScope scope;
      c.tick(k * 0.001, can::monotonicNs() + 2000000000);
      allocations += scope.count();
    }
    thread.step();
    ++k;
    ASSERT_EQ(c.record().mode, Mode::kLocomotion) << "at " << k * 0.001 << " s";
    oldest = std::max(oldest, c.record().plan_age);
    for (bool st : c.record().planned_stance) swung |= !st;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(swung);
  EXPECT_LE(oldest, 2 * opt.locomotion.replan_period + 0.002);
  const double moved = c.estimator().estimate().p_WB.x() - x0;
  EXPECT_GT(moved, 0.6) << "3 s at 0.3 m/s";
  EXPECT_LT(moved, 1.2);
  // A rare plan the planner judges not worth tracking is dropped (the last good one stays).
  EXPECT_LE(thread.stats().failed * 50, thread.stats().published) << thread.stats().failed << " failed";
  EXPECT_GT(thread.stats().published, 50u);
}

// A tick long after the last one (the process was stalled past the drivers' watchdog): DAMPING,
// and the drivers back in motor mode so that the damping acts. (The emulator waits for the next
// SYNC when the drivers are read: in lockstep it is idle between periods.)
TEST(ControllerLoop, AStallPastTheDriversWatchdogDampsAndReArmsTheDrivers) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  const std::string bus = "udp:239.74.163.2:43820";
  Emulated emu(robot, sim::flatWorld(), bus);
  RobotIo io(robot, bus, true);
  Controller c(robot, io, ControllerOptions{});
  std::string why;
  ASSERT_TRUE(c.bringUp(10.0, why)) << why;
  OperatorCommand stand;
  stand.mode = CommandMode::kStand;
  c.command(stand, 0.0);
  for (int k = 1; k < 100; ++k) c.tick(k * 0.001, can::monotonicNs() + 2000000000);
  ASSERT_EQ(c.record().mode, Mode::kStandUp);
  c.tick(0.099 + 0.2, can::monotonicNs() + 2000000000);  // 200 ms later
  EXPECT_EQ(c.record().mode, Mode::kDamping);
  EXPECT_STREQ(c.safety().transition(0).reason, "loop stalled past the drivers' watchdog");
  // The motor-mode frames went out with the commands: the lockstep period counted them, and
  // every driver answered, enabled.
  c.tick(0.300, can::monotonicNs() + 2000000000);
  EXPECT_TRUE(c.record().all_answered);
  EXPECT_EQ(io.stats().malformed_replies, 0u);
  for (const sim::VirtualMotorDriver& d : emu.emulator.drivers()) EXPECT_TRUE(d.enabled());
}

}  // namespace
}  // namespace pronk::runtime
