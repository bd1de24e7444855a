// pronk-emulator: the robot's hardware, emulated. Virtual MIT-mode drivers and an IMU as CAN
// nodes on the robot's buses, an ODE world behind them, ground truth on LCM.
#include "tools/cli.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>

#include "core/common/error.hpp"
#include "core/model/robot_config.hpp"
#include "firmware_if/can_bus.hpp"
#include "sim/emulator.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop = true;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Emulates a robot's hardware behind CAN: one virtual MIT-mode driver per joint, the IMU, an ODE world."};
  app.footer(R"(
Buses: the robot config's motor map puts joint drivers on logical buses 0..3 and the IMU on its
own (4). --bus names the first: vcan0 -> vcan0..vcan4 (SocketCAN; sudo tools/vcan-up 5),
can0 -> can0.., udp -> the userspace bus on ports 43113.. (no root, no kernel CAN needed).
Clock: realtime (the default, as the controller's) runs physics on the wall clock; lockstep
advances one control period per SYNC frame from a controller started with --clock lockstep. Ground truth: LCM channel PRONK_GROUND_TRUTH; run-time faults and
pushes: PRONK_SIM_COMMAND (firmware_if/lcm/sim_command_t.lcm).)");
  // The controller's default clock too: started with defaults, the two work together.
  std::string robot_path, world_path, bus = "udp", clock = "realtime", lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  double rate = 1000.0, duration = 0.0, idle_timeout = 0.0;
  int gt_every = 10;
  app.add_option("robot", robot_path, "robot config, e.g. config/robots/a30.yaml")->required();
  app.add_option("--world", world_path, "world file (config/worlds/*.yaml); default: flat ground");
  app.add_option("--bus", bus, "first bus: vcan0, can0, udp, udp:GROUP:PORT")->capture_default_str();
  app.add_option("--clock", clock, "lockstep or realtime")->capture_default_str();
  app.add_option("--rate", rate, "control rate, Hz (400..1000)")->capture_default_str();
  app.add_option("--duration", duration, "simulated seconds to run (0: until stopped)");
  app.add_option("--idle-timeout", idle_timeout, "lockstep: exit after this many seconds without a SYNC");
  app.add_option("--lcm", lcm_url, "LCM URL for ground truth and commands, or 'none'")->capture_default_str();
  app.add_option("--ground-truth-every", gt_every, "publish ground truth every N control periods")
      ->capture_default_str();
  PRONK_CLI_PARSE(app, argc, argv);

  try {
    if (clock != "lockstep" && clock != "realtime") throw pronk::InputError("--clock", "must be lockstep or realtime");
    if (!(rate >= 400.0 && rate <= 1000.0)) throw pronk::InputError("--rate", "must be 400..1000 Hz");
    if (gt_every < 1) throw pronk::InputError("--ground-truth-every", "must be >= 1");
    const pronk::model::Robot robot = pronk::model::loadRobot(robot_path);
    const pronk::sim::WorldConfig world =
        world_path.empty() ? pronk::sim::flatWorld() : pronk::sim::loadWorldConfig(world_path);
    pronk::sim::EmulatorOptions o;
    o.bus = bus;
    o.lockstep = clock == "lockstep";
    o.control_period = 1.0 / rate;
    o.lcm_url = lcm_url == "none" ? "" : lcm_url;
    o.duration = duration;
    o.idle_timeout = idle_timeout;
    o.ground_truth_decimation = gt_every;
    pronk::sim::Emulator emulator(robot, world, o);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::printf("pronk-emulator: ready: %s on %s, %s at %.0f Hz\n", robot.config.name.c_str(), bus.c_str(),
                clock.c_str(), rate);
    if (!world.setup.empty()) {
      // A world that plays a badly set-up robot says so: nobody should mistake it for the robot's.
      std::printf("pronk-emulator: this robot is badly set up on purpose (%s, setup: %zu joints, %zu id swaps)\n",
                  world.path.c_str(), world.setup.joints.size(), world.setup.swapped_ids.size());
    }
    std::fflush(stdout);
    emulator.run(g_stop);
    const auto& s = emulator.stats();
    std::fprintf(stderr,
                 "pronk-emulator: %.3f s simulated, %llu periods, %llu frames in (%llu lost), %llu replies, "
                 "%llu IMU samples, %llu incomplete periods; sim commands %llu accepted, %llu rejected, %llu "
                 "undecodable\n",
                 emulator.time(), static_cast<unsigned long long>(emulator.periods()),
                 static_cast<unsigned long long>(s.frames_in), static_cast<unsigned long long>(s.frames_lost),
                 static_cast<unsigned long long>(s.replies), static_cast<unsigned long long>(s.imu_samples),
                 static_cast<unsigned long long>(s.incomplete_periods),
                 static_cast<unsigned long long>(emulator.simCommandValidator().accepted()),
                 static_cast<unsigned long long>(emulator.simCommandValidator().rejectedTotal()),
                 static_cast<unsigned long long>(emulator.simCommandCounters().undecodable));
  } catch (const pronk::InputError& e) {
    std::fprintf(stderr, "pronk-emulator: %s\n", e.what());
    return 2;
  } catch (const pronk::can::BusError& e) {
    std::fprintf(stderr, "pronk-emulator: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-emulator: %s\n", e.what());
    return 2;
  }
  return 0;
}
