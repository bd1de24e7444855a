// pronkctl: the operator's command line for pronk-controller (channel PRONK_COMMAND).
//   pronkctl stand | walk | reset | estop
//   pronkctl move --vx 0.3 --yaw-rate 0.2 [--gait trot] [--height 0.45] [--for 5]
// A move streams at --rate (the controller stops a walk whose commands stop for 0.5 s).
#include <lcm/lcm-cpp.hpp>
#include "tools/cli.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "core/runtime/telemetry.hpp"
#include "pronk_lcm/command_t.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Sends operator commands to pronk-controller over LCM."};
  std::string url = "udpm://239.255.76.67:7667?ttl=0", gait;
  double vx = 0, vy = 0, yaw_rate = 0, height = 0, seconds = 0, rate = 20;
  app.add_option("--lcm", url, "LCM URL (the controller's)")->capture_default_str();
  app.require_subcommand(1, 1);
  app.add_subcommand("stand", "stand up (from PASSIVE), or stop walking");
  app.add_subcommand("walk", "start locomotion (from STAND)");
  app.add_subcommand("reset", "leave DAMPING or E_STOP for PASSIVE");
  app.add_subcommand("estop", "emergency stop: damping, latched until a reset");
  CLI::App* move = app.add_subcommand("move", "set the reference motion (streams while --for runs)");
  move->add_option("--vx", vx, "m/s, heading frame");
  move->add_option("--vy", vy, "m/s");
  move->add_option("--yaw-rate", yaw_rate, "rad/s");
  move->add_option("--height", height, "CoM height, m (0: nominal)");
  move->add_option("--gait", gait, "gait name from config/gaits.yaml");
  move->add_option("--for", seconds, "s to keep streaming (0: one message)");
  move->add_option("--rate", rate, "Hz while streaming")->capture_default_str();
  PRONK_CLI_PARSE(app, argc, argv);

  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "pronkctl: cannot open LCM at %s\n", url.c_str());
    return 2;
  }
  const std::string name = app.get_subcommands().front()->get_name();
  pronk_lcm::command_t m{};
  m.mode = name == "stand" ? 1 : name == "walk" ? 2 : name == "reset" ? 3 : 0;
  m.estop = name == "estop";
  m.v_x = vx;
  m.v_y = vy;
  m.yaw_rate = yaw_rate;
  m.body_height = height;
  m.gait = gait;
  if (!(rate > 0 && rate <= 1000)) {
    std::fprintf(stderr, "pronkctl: --rate must be in (0, 1000] Hz\n");
    return 2;
  }
  // A sender id of its own: replay protection is per sender, so no other sender's sequence
  // numbers (or a hostile INT64_MAX) can make this invocation's commands look old.
  m.sender =
      static_cast<std::int64_t>((static_cast<std::uint64_t>(std::random_device{}()) << 31) ^ std::random_device{}());
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int sent = 0;
  do {
    m.utime = pronk::runtime::wallMicros();
    m.sequence = m.utime;  // increases across invocations without state
    if (lcm.publish("PRONK_COMMAND", &m) != 0) {
      std::fprintf(stderr, "pronkctl: publish failed\n");
      return 1;
    }
    ++sent;
    if (seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / rate));
  } while (std::chrono::steady_clock::now() < end);
  std::printf("pronkctl: %s: %d message%s\n", name.c_str(), sent, sent == 1 ? "" : "s");
  return 0;
}
