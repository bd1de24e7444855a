// bench_sim: the emulator's real-time factor, one control period at a time on one core: the
// period's 12 commands decoded by the drivers, physics, 12 replies and the IMU sample encoded and
// sent on the userspace bus. Both robots, on flat ground (config/worlds/flat.yaml) and on the
// rough ground of config/worlds/rough.yaml, at 1 kHz physics and at the 2 kHz the bundled worlds
// use. Args: robot (0 a30, 1 m9), world (0 flat, 1 rough), physics rate (Hz).
//   test/support/in-netns build/release/test/bench_sim
#include <benchmark/benchmark.h>

#include "core/model/robot_config.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "sim/emulator.hpp"
#include "test/support/random_robot.hpp"

namespace {

using namespace pronk;

void BM_EmulatorPeriod(benchmark::State& state) {
  const char* robot_name = state.range(0) == 0 ? "a30" : "m9";
  const bool rough = state.range(1) == 1;
  const double physics_dt = 1.0 / static_cast<double>(state.range(2));
  const model::Robot robot = model::loadRobot(test::robotConfigPath(robot_name));
  sim::WorldConfig w = rough ? sim::loadWorldConfig(test::sourceDir() + "/config/worlds/rough.yaml") : sim::flatWorld();
  w.physics_dt = physics_dt;
  w.start_position = Eigen::Vector3d(0.0, 0.0, -1.0);  // standing at the robot's nominal height
  sim::EmulatorOptions o;
  o.bus = "udp:239.74.163.2:23500";
  o.lcm_url = "";
  sim::Emulator e(robot, w, o);
  std::vector<can::CanFrame> commands;
  for (const auto& m : robot.config.motors) {
    e.deliver(m.bus, can::mit::specialFrame(can::mit::Special::kEnterMotorMode, static_cast<std::uint32_t>(m.id)));
  }
  for (int k = 0; k < robot.model.nj; ++k) {
    const auto& m = robot.config.motors[k];
    can::CanFrame f;
    can::mit::encodeCommand({m.direction * robot.config.nominal_joints[k], 0.0, 200.0, 10.0, 0.0},
                            *can::mit::findActuator(m.model), static_cast<std::uint32_t>(m.id), f);
    commands.push_back(f);
  }
  const double t0 = e.time();
  for (auto _ : state) {
    for (int k = 0; k < robot.model.nj; ++k) e.deliver(robot.config.motors[k].bus, commands[k]);
    e.stepPeriod();
  }
  state.counters["real_time_factor"] =
      benchmark::Counter((e.time() - t0), benchmark::Counter::kIsRate);  // simulated s per wall s
  state.SetLabel(std::string(robot_name) + (rough ? " rough" : " flat"));
}
BENCHMARK(BM_EmulatorPeriod)->ArgsProduct({{0, 1}, {0, 1}, {1000, 2000}})->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
