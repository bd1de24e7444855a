// pronkctl: the operator's command line for pronk-controller (channel PRONK_COMMAND), and for the
// emulator's faults and pushes (PRONK_SIM_COMMAND).
//   pronkctl stand | walk | reset | estop
//   pronkctl move --vx 0.3 --yaw-rate 0.2 [--gait trot] [--height 0.45] [--for 5]
//   pronkctl sim push --force 0 150 0 --duration 0.2 | sim silence --joint LF_KFE | sim frame_loss --value 0.1
// A move streams at --rate (the controller stops a walk whose commands stop for 0.5 s). A sim
// command waits for the emulator's answer (PRONK_SIM_ANSWER): exit 0 accepted, 1 rejected (the
// reason printed), 3 no answer.
#include <lcm/lcm-cpp.hpp>
#include "tools/cli.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/runtime/telemetry.hpp"
#include "pronk_lcm/command_t.hpp"
#include "pronk_lcm/sim_answer_t.hpp"
#include "pronk_lcm/sim_command_t.hpp"

namespace {

// The emulator's answer to one sim command, picked out by the command's utime.
struct AnswerWait {
  std::int64_t command_utime = 0;
  bool answered = false;
  pronk_lcm::sim_answer_t answer;
};

void onAnswer(const lcm::ReceiveBuffer* rb, const std::string&, AnswerWait* w) {
  pronk_lcm::sim_answer_t a;
  if (a.decode(rb->data, 0, static_cast<int>(rb->data_size)) < 0 || a.command_utime != w->command_utime) return;
  w->answer = a;
  w->answered = true;
}

// Publishes the command and waits up to `timeout` s for its answer.
int sendSimCommand(lcm::LCM& lcm, pronk_lcm::sim_command_t& m, double timeout, const std::string& url) {
  AnswerWait wait;
  lcm.subscribeFunction("PRONK_SIM_ANSWER", &onAnswer, &wait);
  m.utime = pronk::runtime::wallMicros();
  wait.command_utime = m.utime;
  if (lcm.publish("PRONK_SIM_COMMAND", &m) != 0) {
    std::fprintf(stderr, "pronkctl: publish failed\n");
    return 1;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!wait.answered && std::chrono::steady_clock::now() < end) lcm.handleTimeout(20);
  if (!wait.answered) {
    std::fprintf(stderr,
                 "pronkctl: sim %s: no answer from an emulator on %s within %.1f s (is it running, with --lcm?)\n",
                 m.action.c_str(), url.c_str(), timeout);
    return 3;
  }
  if (!wait.answer.accepted) {
    std::fprintf(stderr, "pronkctl: sim %s: rejected by the emulator: %s\n", m.action.c_str(),
                 wait.answer.reason.c_str());
    return 1;
  }
  std::printf("pronkctl: sim %s: accepted\n", m.action.c_str());
  return 0;
}

}  // namespace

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
  CLI::App* sim = app.add_subcommand("sim", "a fault or push in the emulator (waits for its answer)");
  std::string action, joint;
  int bus = -1;
  double value = 0, duration = 0, timeout = 1.0;
  std::vector<double> force{0, 0, 0}, torque{0, 0, 0};
  sim->add_option("action", action,
                  "silence | garbage | revive | rest (--joint), unplug | replug (--bus), frame_loss (--value, "
                  "probability), extra_delay (--value, s), imu_dropout | imu_restore, push (--force/--torque, "
                  "--duration)")
      ->required();
  sim->add_option("--joint", joint, "joint name, as in the robot config");
  sim->add_option("--bus", bus, "logical bus");
  sim->add_option("--value", value, "frame_loss: 0..1; extra_delay: s");
  sim->add_option("--force", force, "N, world frame (x y z)")->expected(3);
  sim->add_option("--torque", torque, "N·m, world frame (x y z)")->expected(3);
  sim->add_option("--duration", duration, "push, s");
  sim->add_option("--timeout", timeout, "s to wait for the emulator's answer")->capture_default_str();
  PRONK_CLI_PARSE(app, argc, argv);

  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "pronkctl: cannot open LCM at %s\n", url.c_str());
    return 2;
  }
  const std::string name = app.get_subcommands().front()->get_name();
  if (name == "sim") {
    if (!(timeout > 0 && timeout <= 60)) {
      std::fprintf(stderr, "pronkctl: --timeout must be in (0, 60] s\n");
      return 2;
    }
    // Validation is the emulator's: it knows the robot's joints and buses, and says why not.
    pronk_lcm::sim_command_t c{};
    c.action = action;
    c.joint = joint;
    c.bus = bus;
    c.value = value;
    c.duration = duration;
    for (int i = 0; i < 3; ++i) {
      c.force[i] = force[static_cast<std::size_t>(i)];
      c.torque[i] = torque[static_cast<std::size_t>(i)];
    }
    return sendSimCommand(lcm, c, timeout, url);
  }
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
