// pronkctl: the operator's command line for pronk-controller (channel PRONK_COMMAND), and for the
// emulator's faults and pushes (PRONK_SIM_COMMAND).
//   pronkctl stand | walk | reset | estop
//   pronkctl move --vx 0.3 --yaw-rate 0.2 [--gait trot] [--height 0.45] [--for 5]
//   pronkctl status | watch
//   pronkctl joy [--device /dev/input/eventN]     (the layout: tools/gamepad.hpp)
//   pronkctl sim push --force 0 150 0 --duration 0.2 | sim silence --joint LF_KFE | sim frame_loss --value 0.1
// Every command waits for its answer (the controller's PRONK_COMMAND_ACK, the emulator's
// PRONK_SIM_ANSWER) and says what became of it: exit 0 taken (clamped fields are named), 1
// rejected or refused (the reason printed), 3 no answer. `stand` from PASSIVE also waits for the
// stand-up to end in STAND. A move streams at --rate while --for runs; a walk whose commands stop
// walks on the spot after the controller's command timeout (0.5 s).
#include <poll.h>
#include <lcm/lcm-cpp.hpp>
#include "tools/cli.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/runtime/modes.hpp"
#include "core/runtime/telemetry.hpp"
#include "pronk_lcm/command_ack_t.hpp"
#include "pronk_lcm/command_t.hpp"
#include "pronk_lcm/controller_state_t.hpp"
#include "pronk_lcm/sim_answer_t.hpp"
#include "pronk_lcm/sim_command_t.hpp"
#include "tools/gamepad.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop = true;
}

Clock::time_point after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// What pronkctl hears back: the acknowledgements of its own commands (its sender id), the
// controller's newest state, the emulator's answer to a sim command.
struct Heard {
  std::int64_t sender = 0;
  std::vector<pronk_lcm::command_ack_t> acks;
  bool have_state = false;
  pronk_lcm::controller_state_t state;
  Clock::time_point state_at;
  std::int64_t sim_utime = 0;
  bool sim_answered = false;
  pronk_lcm::sim_answer_t sim_answer;
};

template <class Msg>
bool decode(const lcm::ReceiveBuffer* rb, Msg& m) {
  return m.decode(rb->data, 0, static_cast<int>(rb->data_size)) >= 0;
}

void onAck(const lcm::ReceiveBuffer* rb, const std::string&, Heard* h) {
  pronk_lcm::command_ack_t a;
  if (decode(rb, a) && a.sender == h->sender) h->acks.push_back(a);
}

void onState(const lcm::ReceiveBuffer* rb, const std::string&, Heard* h) {
  pronk_lcm::controller_state_t s;
  if (!decode(rb, s)) return;
  h->state = s;
  h->have_state = true;
  h->state_at = Clock::now();
}

void onSimAnswer(const lcm::ReceiveBuffer* rb, const std::string&, Heard* h) {
  pronk_lcm::sim_answer_t a;
  if (!decode(rb, a) || a.command_utime != h->sim_utime) return;
  h->sim_answer = a;
  h->sim_answered = true;
}

// Handles LCM until `until` or `done()`.
template <class Done>
void listen(lcm::LCM& lcm, Clock::time_point until, Done done) {
  while (!done() && !g_stop && Clock::now() < until) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    lcm.handleTimeout(static_cast<int>(std::clamp<long long>(left, 1, 20)));
  }
}

const pronk_lcm::command_ack_t* ackFor(const Heard& h, std::int64_t sequence) {
  for (const pronk_lcm::command_ack_t& a : h.acks)
    if (a.sequence == sequence) return &a;
  return nullptr;
}

const char* outcomeName(int outcome) {
  switch (outcome) {
    case 0:
      return "accepted";
    case 1:
      return "accepted";
    case 2:
      return "rejected";
    case 3:
      return "refused";
  }
  return "?";
}

// One line for an acknowledgement: "walk: accepted: LOCOMOTION, gait trot".
void printAck(const std::string& what, const pronk_lcm::command_ack_t& a) {
  const bool bad = a.outcome >= 2;
  std::FILE* out = bad ? stderr : stdout;
  std::fprintf(out, "pronkctl: %s: %s", what.c_str(), outcomeName(a.outcome));
  if (!a.reason.empty()) std::fprintf(out, ", %s", a.reason.c_str());
  std::fprintf(out, " (mode %s%s%s)\n", a.mode.c_str(), a.gait.empty() ? "" : ", gait ", a.gait.c_str());
  if (!a.note.empty()) std::fprintf(stderr, "pronkctl: note: %s\n", a.note.c_str());
}

int noAnswer(const std::string& what, const std::string& who, const std::string& url, double timeout) {
  std::fprintf(stderr, "pronkctl: %s: no answer from %s on %s within %.1f s (is it running, with this --lcm?)\n",
               what.c_str(), who.c_str(), url.c_str(), timeout);
  return 3;
}

// Publishes the sim command and waits up to `timeout` s for the emulator's answer.
int sendSimCommand(lcm::LCM& lcm, Heard& h, pronk_lcm::sim_command_t& m, double timeout, const std::string& url) {
  lcm.subscribeFunction("PRONK_SIM_ANSWER", &onSimAnswer, &h);
  m.utime = pronk::runtime::wallMicros();
  h.sim_utime = m.utime;
  if (lcm.publish("PRONK_SIM_COMMAND", &m) != 0) {
    std::fprintf(stderr, "pronkctl: publish failed\n");
    return 1;
  }
  listen(lcm, after(timeout), [&] { return h.sim_answered; });
  const std::string what = "sim " + m.action;
  if (!h.sim_answered) return noAnswer(what, "an emulator", url, timeout);
  if (!h.sim_answer.accepted) {
    std::fprintf(stderr, "pronkctl: %s: rejected by the emulator: %s\n", what.c_str(), h.sim_answer.reason.c_str());
    return 1;
  }
  std::printf("pronkctl: %s: accepted\n", what.c_str());
  return 0;
}

// The base velocity in the heading frame and the yaw rate, from the state's world-frame velocity
// and base-frame angular velocity.
Eigen::Vector3d headingVelocity(const pronk_lcm::controller_state_t& s) {
  const Eigen::Quaterniond q(s.quaternion[3], s.quaternion[0], s.quaternion[1], s.quaternion[2]);
  const double yaw = pronk::runtime::headingOf(q);
  const Eigen::Vector2d v = Eigen::Rotation2Dd(-yaw) * Eigen::Vector2d(s.velocity[0], s.velocity[1]);
  const Eigen::Vector3d w_W = q * Eigen::Vector3d(s.angular_velocity[0], s.angular_velocity[1], s.angular_velocity[2]);
  return {v.x(), v.y(), w_W.z()};
}

// The status block: what someone at the robot wants to see at a glance.
void printStatus(const pronk_lcm::controller_state_t& s, double age_s) {
  const Eigen::Quaterniond q(s.quaternion[3], s.quaternion[0], s.quaternion[1], s.quaternion[2]);
  const Eigen::Vector3d z_B = q.conjugate() * Eigen::Vector3d::UnitZ();
  const double roll = std::atan2(z_B.y(), z_B.z()), pitch = -std::asin(std::clamp(z_B.x(), -1.0, 1.0));
  const Eigen::Vector3d v = headingVelocity(s);
  const bool fault = s.mode == "DAMPING" || s.mode == "E_STOP";
  std::printf("controller  t %.3f s  mode %s  gait %s%s\n", static_cast<double>(s.utime) * 1e-6, s.mode.c_str(),
              s.gait.empty() ? "-" : s.gait.c_str(), age_s > 1.0 ? "  (NOT HEARD FOR A WHILE)" : "");
  if (age_s > 1.0) std::printf("            last state %.1f s ago\n", age_s);
  if (s.last_transition.empty())
    std::printf("last event  none\n");
  else
    std::printf("last event  %s, at %.3f s\n", s.last_transition.c_str(), s.last_transition_time);
  std::printf("faults      %s\n", fault ? ("IN " + s.mode + ": reset, then stand").c_str() : "none");
  std::printf("velocity    commanded v_x %+.2f v_y %+.2f m/s, yaw %+.2f rad/s%s\n", s.command[0], s.command[1],
              s.command[2], s.motion_timed_out ? "  (no command for the timeout: walking on the spot)" : "");
  std::printf("            estimated v_x %+.2f v_y %+.2f m/s, yaw %+.2f rad/s\n", v.x(), v.y(), v.z());
  std::printf("base        height %.3f m  roll %+.1f°  pitch %+.1f°\n", s.position[2], roll * 180 / M_PI,
              pitch * 180 / M_PI);
  std::printf("contacts   ");
  for (int f = 0; f < pronk::model::kLegs; ++f)
    std::printf(" %s %s %4.0f N", pronk::model::kRoleLabels[f], s.contact[f] ? "down" : "air ",
                std::abs(s.normal_force[f]) < 0.5 ? 0.0 : s.normal_force[f]);
  static const char* kWbc[] = {"not running", "ok", "slack used", "FAILED"};
  std::printf("\nWBC         %s\n", kWbc[std::clamp(s.wbc_status + 1, 0, 3)]);
  std::printf("timing      compute max %.0f µs, wake jitter max %.0f µs, deadline misses %lld in %lld periods\n",
              s.compute_us_max, s.wake_jitter_us_max, static_cast<long long>(s.deadline_misses),
              static_cast<long long>(s.periods));
  std::printf(
      "bus         missed replies max %d, malformed %lld, unknown %lld, send failures %lld, foreign %lld, duplicate "
      "%lld, conflicting %lld, frames clamped %lld\n",
      s.missed_replies_max, static_cast<long long>(s.malformed_replies), static_cast<long long>(s.unknown_frames),
      static_cast<long long>(s.send_failures), static_cast<long long>(s.foreign_commands),
      static_cast<long long>(s.duplicate_replies), static_cast<long long>(s.conflicting_replies),
      static_cast<long long>(s.frames_clamped));
  std::printf("commands    accepted %lld, clamped %lld, rejected %lld, refused %lld, undecodable %lld\n",
              static_cast<long long>(s.commands_accepted), static_cast<long long>(s.commands_clamped),
              static_cast<long long>(s.commands_rejected), static_cast<long long>(s.commands_refused),
              static_cast<long long>(s.commands_undecodable));
  std::fflush(stdout);
}

int status(lcm::LCM& lcm, Heard& h, double timeout, const std::string& url) {
  lcm.subscribeFunction("PRONK_STATE", &onState, &h);
  listen(lcm, after(timeout), [&] { return h.have_state; });
  if (!h.have_state) return noAnswer("status", "a controller", url, timeout);
  printStatus(h.state, 0.0);
  return 0;
}

// Live: the block redrawn at `hz` until Ctrl-C or `seconds` (0: until Ctrl-C).
int watch(lcm::LCM& lcm, Heard& h, double seconds, double hz, const std::string& url) {
  lcm.subscribeFunction("PRONK_STATE", &onState, &h);
  const auto end = seconds > 0 ? after(seconds) : Clock::time_point::max();
  while (!g_stop && Clock::now() < end) {
    listen(lcm, after(1.0 / hz), [] { return false; });
    std::printf("\033[H\033[2J");  // home, clear: the block in place
    if (!h.have_state) {
      std::printf("pronkctl watch: waiting for a controller on %s ...\n", url.c_str());
      std::fflush(stdout);
      continue;
    }
    printStatus(h.state, std::chrono::duration<double>(Clock::now() - h.state_at).count());
  }
  return h.have_state ? 0 : 3;
}

struct CommandArgs {
  double seconds = 0, rate = 20, timeout = 1.0, settle = 10.0;
  bool no_wait = false;
};

// Publishes `m` (once, or streaming), waits for its acknowledgements and reports them.
int sendCommand(lcm::LCM& lcm, Heard& h, pronk_lcm::command_t& m, const std::string& what, const CommandArgs& a,
                const std::string& url) {
  lcm.subscribeFunction("PRONK_COMMAND_ACK", &onAck, &h);
  lcm.subscribeFunction("PRONK_STATE", &onState, &h);
  m.sender = h.sender;
  const auto end = after(a.seconds);
  std::vector<std::int64_t> sent;
  do {
    m.utime = pronk::runtime::wallMicros();
    m.sequence = m.utime;  // increases across invocations without state
    if (lcm.publish("PRONK_COMMAND", &m) != 0) {
      std::fprintf(stderr, "pronkctl: publish failed\n");
      return 1;
    }
    sent.push_back(m.sequence);
    if (a.seconds > 0) listen(lcm, after(1.0 / a.rate), [] { return false; });
  } while (Clock::now() < end && !g_stop);
  listen(lcm, after(a.timeout), [&] { return ackFor(h, sent.back()) != nullptr; });
  if (h.acks.empty()) return noAnswer(what, "a controller", url, a.timeout);

  int rejected = 0, refused = 0, clamped = 0;
  const pronk_lcm::command_ack_t* first_bad = nullptr;
  const pronk_lcm::command_ack_t* first_clamp = nullptr;
  for (const pronk_lcm::command_ack_t& k : h.acks) {
    rejected += k.outcome == 2;
    refused += k.outcome == 3;
    clamped += k.outcome == 1;
    if (k.outcome >= 2 && first_bad == nullptr) first_bad = &k;
    if (k.outcome == 1 && first_clamp == nullptr) first_clamp = &k;
  }
  const pronk_lcm::command_ack_t& last = h.acks.back();
  if (sent.size() == 1) {
    printAck(what, last);
  } else {
    if (first_clamp != nullptr) printAck(what + " (first clamped)", *first_clamp);
    if (first_bad != nullptr) printAck(what + " (first not taken)", *first_bad);
    std::printf("pronkctl: %s: %zu sent, %zu answered: %zu accepted (%d clamped), %d rejected, %d refused; mode %s\n",
                what.c_str(), sent.size(), h.acks.size(), h.acks.size() - static_cast<std::size_t>(rejected + refused),
                clamped, rejected, refused, last.mode.c_str());
    if (!last.note.empty()) std::fprintf(stderr, "pronkctl: note: %s\n", last.note.c_str());
  }
  if (rejected + refused > 0) return 1;

  // A stand-up takes its time, and a walk asked for just after one waits for the stand to
  // settle: wait for the mode asked for (or the fault that came instead).
  const bool standing_up = what == "stand" && last.mode == "STAND_UP";
  const bool walk_waits = what == "walk" && last.mode == "STAND";
  if ((standing_up || walk_waits) && !a.no_wait) {
    const std::string from = last.mode, want = standing_up ? "STAND" : "LOCOMOTION";
    h.have_state = false;
    std::string mode = from;
    listen(lcm, after(a.settle), [&] {
      if (h.have_state) mode = h.state.mode;
      return mode != from && h.have_state;
    });
    if (mode == want) {
      std::printf("pronkctl: %s: %s\n", what.c_str(), want.c_str());
      return 0;
    }
    if (mode == from) {
      std::fprintf(stderr, "pronkctl: %s: still in %s after %.0f s\n", what.c_str(), from.c_str(), a.settle);
      return 3;
    }
    std::fprintf(stderr, "pronkctl: %s: ended in %s: %s\n", what.c_str(), mode.c_str(),
                 h.state.last_transition.c_str());
    return 1;
  }
  return 0;
}

struct JoyArgs {
  std::string device;
  std::vector<std::string> gaits{"trot", "walking_trot", "static_walk"};
  pronk::joy::MotionLimits limits;
  double rate = 20;
};

// The gamepad as the operator's controls: mode buttons sent at once (stand and walk only with
// the dead man held, the e-stop always), the sticks' motion streamed at --rate while the dead man
// is held, one zero-motion command when it is let go, when the gamepad is lost and at exit. Each
// answer that is not a plain acceptance is printed, as is every mode button's.
int joy(lcm::LCM& lcm, Heard& h, const JoyArgs& a, const std::string& url) {
  using pronk::joy::Action;
  std::unique_ptr<pronk::joy::GamepadDevice> device;
  try {
    device = std::make_unique<pronk::joy::GamepadDevice>(a.device);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronkctl: joy: %s\n", e.what());
    return 1;
  }
  pronk::joy::Gamepad pad;
  device->describe(pad);
  lcm.subscribeFunction("PRONK_COMMAND_ACK", &onAck, &h);
  std::printf("pronkctl: joy: %s (%s) on %s: hold LB/L1 to move; A stand, Y walk, X gait (%s), B e-stop, Back reset\n",
              device->name().c_str(), device->path().c_str(), url.c_str(), a.gaits.front().c_str());
  std::fflush(stdout);

  std::size_t gait = 0;
  bool gait_pending = false;                                  // a gait change not yet sent
  std::vector<std::pair<std::int64_t, std::string>> watched;  // mode commands whose answer is printed
  std::size_t acks_seen = 0;
  bool clamp_reported = false;
  auto publish = [&](int mode, bool estop, const pronk::joy::Motion& v, const char* what) {
    pronk_lcm::command_t m{};
    m.sender = h.sender;
    m.utime = pronk::runtime::wallMicros();
    m.sequence = m.utime;
    m.mode = static_cast<int8_t>(mode);
    m.estop = estop;
    m.v_x = v.v_x;
    m.v_y = v.v_y;
    m.yaw_rate = v.yaw_rate;
    if (gait_pending || mode != 0) m.gait = a.gaits[gait];
    gait_pending = false;
    lcm.publish("PRONK_COMMAND", &m);
    if (what != nullptr) watched.emplace_back(m.sequence, what);
  };
  auto onAction = [&](Action act) {
    switch (act) {
      case Action::kEStop:
        publish(0, true, {}, "e-stop");
        break;
      case Action::kReset:
        publish(3, false, {}, "reset");
        break;
      case Action::kStand:
        publish(1, false, {}, "stand");
        break;
      case Action::kWalk:
        publish(2, false, pad.motion(a.limits), "walk");
        break;
      case Action::kNextGait:
        gait = (gait + 1) % a.gaits.size();
        gait_pending = true;
        std::printf("pronkctl: joy: gait %s\n", a.gaits[gait].c_str());
        publish(0, false, pad.motion(a.limits), nullptr);
        break;
      case Action::kDeadManReleased:
        publish(0, false, {}, nullptr);
        std::printf("pronkctl: joy: dead man released: motion stopped\n");
        break;
      case Action::kNeedDeadMan:
        std::printf("pronkctl: joy: hold LB/L1 (the dead man) to stand or walk\n");
        break;
      case Action::kNone:
        break;
    }
    std::fflush(stdout);
  };

  auto next_send = Clock::now();
  int rc = 0;
  while (!g_stop) {
    pollfd fds[2] = {{device->fd(), POLLIN, 0}, {lcm.getFileno(), POLLIN, 0}};
    const auto wait_ms = std::chrono::duration_cast<std::chrono::milliseconds>(next_send - Clock::now()).count();
    ::poll(fds, 2, static_cast<int>(std::clamp<long long>(wait_ms, 0, 50)));
    if ((fds[0].revents & (POLLIN | POLLERR | POLLHUP)) && !device->drain(pad, onAction)) {
      publish(0, false, {}, nullptr);
      std::fprintf(stderr, "pronkctl: joy: the gamepad is gone (%s): motion stopped\n", device->path().c_str());
      rc = 1;
      break;
    }
    if (fds[1].revents & POLLIN) lcm.handleTimeout(0);
    if (pad.deadMan() && Clock::now() >= next_send) {
      publish(0, false, pad.motion(a.limits), nullptr);
      next_send = after(1.0 / a.rate);
    }
    // Answers: every mode button's, and the first clamp and every rejection of the stream.
    for (; acks_seen < h.acks.size(); ++acks_seen) {
      const pronk_lcm::command_ack_t& k = h.acks[acks_seen];
      auto w = std::find_if(watched.begin(), watched.end(), [&](const auto& x) { return x.first == k.sequence; });
      if (w != watched.end()) {
        printAck(w->second, k);
        watched.erase(w);
      } else if (k.outcome >= 2 || (k.outcome == 1 && !clamp_reported)) {
        printAck("move", k);
        clamp_reported = clamp_reported || k.outcome == 1;
      }
    }
    h.acks.erase(h.acks.begin(), h.acks.begin() + static_cast<std::ptrdiff_t>(acks_seen));
    acks_seen = 0;
  }
  if (rc == 0) publish(0, false, {}, nullptr);  // leaving: nothing keeps moving on our word
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sends operator commands to pronk-controller over LCM and reports what became of them."};
  app.footer(R"(
Exit codes: 0 taken, 1 rejected or refused (the reason is printed), 2 bad arguments, 3 no answer
(no controller, or emulator, on this LCM URL).)");
  std::string url = "udpm://239.255.76.67:7667?ttl=0", gait;
  double vx = 0, vy = 0, yaw_rate = 0, height = 0;
  CommandArgs ca;
  app.add_option("--lcm", url, "LCM URL (the controller's)")->capture_default_str();
  app.add_option("--timeout", ca.timeout, "s to wait for an answer")->capture_default_str();
  app.require_subcommand(1, 1);
  app.fallthrough();  // --lcm and --timeout after the subcommand too
  CLI::App* stand = app.add_subcommand("stand", "stand up (from PASSIVE, waiting for STAND), or stop walking");
  stand->add_flag("--no-wait", ca.no_wait, "do not wait for the stand-up to finish");
  stand->add_option("--settle", ca.settle, "s to wait for the stand-up to finish")->capture_default_str();
  CLI::App* walk = app.add_subcommand("walk", "start locomotion (from STAND), on the spot until a move");
  walk->add_flag("--no-wait", ca.no_wait, "do not wait for LOCOMOTION (a walk just after a stand-up waits 0.3 s)");
  app.add_subcommand("reset", "leave DAMPING or E_STOP for PASSIVE");
  app.add_subcommand("estop", "emergency stop: damping, latched until a reset");
  CLI::App* move = app.add_subcommand("move", "set the reference motion (streams while --for runs)");
  move->add_option("--vx", vx, "m/s, heading frame");
  move->add_option("--vy", vy, "m/s");
  move->add_option("--yaw-rate", yaw_rate, "rad/s");
  move->add_option("--height", height, "CoM height, m (0: nominal)");
  move->add_option("--gait", gait, "gait name from config/gaits.yaml");
  move->add_option("--for", ca.seconds, "s to keep streaming (0: one message)");
  move->add_option("--rate", ca.rate, "Hz while streaming")->capture_default_str();
  app.add_subcommand("status", "the controller's state, once");
  CLI::App* watch_cmd = app.add_subcommand("watch", "the controller's state, live (Ctrl-C ends it)");
  double watch_for = 0, watch_hz = 5;
  watch_cmd->add_option("--for", watch_for, "s to watch (0: until Ctrl-C)");
  watch_cmd->add_option("--hz", watch_hz, "redraws per second")->capture_default_str();
  CLI::App* joy_cmd = app.add_subcommand("joy", "drive from a gamepad (evdev; Xbox and PlayStation layouts)");
  JoyArgs ja;
  joy_cmd->add_option("--device", ja.device, "/dev/input/eventN (default: the first gamepad)");
  joy_cmd->add_option("--gaits", ja.gaits, "the gaits X/Square cycles through, the first at start")
      ->delimiter(',')
      ->capture_default_str();
  joy_cmd->add_option("--max-vx", ja.limits.v_x, "m/s at full stick")->capture_default_str();
  joy_cmd->add_option("--max-vy", ja.limits.v_y, "m/s at full stick")->capture_default_str();
  joy_cmd->add_option("--max-yaw-rate", ja.limits.yaw_rate, "rad/s at full stick")->capture_default_str();
  joy_cmd->add_option("--rate", ja.rate, "Hz of the motion stream")->capture_default_str();
  CLI::App* sim = app.add_subcommand("sim", "a fault or push in the emulator (waits for its answer)");
  std::string action, joint;
  int bus = -1;
  double value = 0, duration = 0;
  std::vector<double> force{0, 0, 0}, torque{0, 0, 0};
  sim->add_option("action", action,
                  "silence | garbage | revive | rest | power_cycle (--joint), unplug | replug (--bus), "
                  "frame_loss (--value, probability), extra_delay (--value, s), imu_dropout | imu_restore, "
                  "push (--force/--torque, --duration)")
      ->required();
  sim->add_option("--joint", joint, "joint name, as in the robot config");
  sim->add_option("--bus", bus, "logical bus");
  sim->add_option("--value", value, "frame_loss: 0..1; extra_delay: s");
  sim->add_option("--force", force, "N, world frame (x y z)")->expected(3);
  sim->add_option("--torque", torque, "N·m, world frame (x y z)")->expected(3);
  sim->add_option("--duration", duration, "push, s");
  PRONK_CLI_PARSE(app, argc, argv);

  if (!(ca.timeout > 0 && ca.timeout <= 60)) {
    std::fprintf(stderr, "pronkctl: --timeout must be in (0, 60] s\n");
    return 2;
  }
  if (!(ca.rate > 0 && ca.rate <= 1000) || !(watch_hz > 0 && watch_hz <= 100) || !(ca.settle > 0) ||
      !(ca.seconds >= 0) || !(watch_for >= 0)) {
    std::fprintf(stderr, "pronkctl: --rate must be in (0, 1000] Hz, --hz in (0, 100], --settle > 0, --for ≥ 0\n");
    return 2;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "pronkctl: cannot open LCM at %s\n", url.c_str());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  Heard heard;
  // A sender id of its own: replay protection is per sender, so no other sender's sequence
  // numbers (or a hostile INT64_MAX) can make this invocation's commands look old.
  heard.sender =
      static_cast<std::int64_t>((static_cast<std::uint64_t>(std::random_device{}()) << 31) ^ std::random_device{}());
  const std::string name = app.get_subcommands().front()->get_name();
  if (name == "status") return status(lcm, heard, ca.timeout, url);
  if (name == "watch") return watch(lcm, heard, watch_for, watch_hz, url);
  if (name == "joy") {
    if (ja.gaits.empty() || !(ja.rate > 0 && ja.rate <= 1000) || !(ja.limits.v_x >= 0) || !(ja.limits.v_y >= 0) ||
        !(ja.limits.yaw_rate >= 0)) {
      std::fprintf(stderr, "pronkctl: joy: --gaits must name a gait, --rate be in (0, 1000] Hz, the limits ≥ 0\n");
      return 2;
    }
    return joy(lcm, heard, ja, url);
  }
  if (name == "sim") {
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
    return sendSimCommand(lcm, heard, c, ca.timeout, url);
  }
  pronk_lcm::command_t m{};
  m.mode = name == "stand" ? 1 : name == "walk" ? 2 : name == "reset" ? 3 : 0;
  m.estop = name == "estop";
  m.v_x = vx;
  m.v_y = vy;
  m.yaw_rate = yaw_rate;
  m.body_height = height;
  m.gait = gait;
  return sendCommand(lcm, heard, m, name, ca, url);
}
