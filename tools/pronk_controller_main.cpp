// pronk-controller: the robot's fixed-rate control loop over CAN (issue 5). Every period it reads
// the replies and the IMU, estimates, runs the safety state machine, controls and sends every
// command; a second thread publishes telemetry and takes operator commands over LCM.
#include <sched.h>
#include <sys/mman.h>
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "core/common/error.hpp"
#include "core/planning/gait.hpp"
#include "core/planning/plan_telemetry.hpp"
#include "core/planning/planner_thread.hpp"
#include "core/runtime/controller.hpp"
#include "core/runtime/telemetry.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop = true;
}

long residentKiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// Latency histogram in 1 µs bins up to 20 ms: percentiles of an indefinite run in fixed memory.
struct Histogram {
  std::vector<std::uint64_t> bins = std::vector<std::uint64_t>(20001, 0);
  std::uint64_t n = 0;
  double max_us = 0.0;
  void add(double us) {
    bins[static_cast<std::size_t>(std::clamp(us, 0.0, 20000.0))]++;
    ++n;
    max_us = std::max(max_us, us);
  }
  double pct(double p) const {
    std::uint64_t acc = 0;
    for (std::size_t i = 0; i < bins.size(); ++i)
      if ((acc += bins[i]) >= static_cast<std::uint64_t>(p * static_cast<double>(n))) return static_cast<double>(i);
    return max_us;
  }
};

// Real-time set-up: each step that is not permitted says so once and the loop runs without it.
void realtimeSetup(int cpu, int priority) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::fprintf(stderr, "pronk-controller: warning: mlockall failed (%s): pages may fault in the loop\n",
                 std::strerror(errno));
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    std::fprintf(stderr,
                 "pronk-controller: warning: SCHED_FIFO %d refused (%s): running at normal priority "
                 "(needs root or CAP_SYS_NICE / an rtprio limit)\n",
                 priority, std::strerror(errno));
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0)
      std::fprintf(stderr, "pronk-controller: warning: CPU affinity %d refused (%s)\n", cpu, std::strerror(errno));
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pronk;
  using namespace pronk::runtime;
  CLI::App app{"The robot's control loop: CAN in, estimation, safety, control, CAN out; LCM beside it."};
  app.footer(R"(
Clocks: realtime (absolute deadlines on CLOCK_MONOTONIC) or lockstep (the emulator paces: each
period ends with a SYNC and waits for that period's replies; tests and CI).
LCM: the default URL has ttl=0, so telemetry and commands stay on this machine. Another URL (a
ttl above 0) lets anything on that network read the telemetry and command the robot.
Exit codes: 0 stopped cleanly, 1 the motors did not come up, 2 bad arguments or configuration.)");
  std::string robot_path, bus = "udp", clock = "realtime", lcm_url = "udpm://239.255.76.67:7667?ttl=0", gaits_path;
  double rate = 1000.0, duration = 0.0, command_timeout = 0.5, bring_up_timeout = 10.0, lockstep_timeout = 2.0;
  int decimation = 10, cpu = -1, priority = 80;
  bool stand = false;
  app.add_option("robot", robot_path, "robot config, e.g. config/robots/a30.yaml")->required();
  app.add_option("--bus", bus, "first bus: vcan0, can0, udp, udp:GROUP:PORT")->capture_default_str();
  app.add_option("--clock", clock, "realtime or lockstep")->capture_default_str();
  app.add_option("--rate", rate, "control rate, Hz (400..1000)")->capture_default_str();
  app.add_option("--lcm", lcm_url, "LCM URL, or 'none'")->capture_default_str();
  app.add_option("--gaits", gaits_path,
                 "gait library (default: gaits.yaml beside the robot's folder, e.g. config/gaits.yaml); without one "
                 "the robot stands but does not walk");
  app.add_option("--duration", duration, "seconds of controller time to run (0: until SIGINT/SIGTERM)");
  app.add_option("--decimation", decimation, "publish the state every N periods")->capture_default_str();
  app.add_option("--cpu", cpu, "pin the loop to this CPU");
  app.add_option("--priority", priority, "SCHED_FIFO priority")->capture_default_str();
  app.add_option("--bring-up-timeout", bring_up_timeout, "s to wait for every motor")->capture_default_str();
  app.add_option("--lockstep-timeout", lockstep_timeout, "lockstep: wall s to wait for a period's replies")
      ->capture_default_str();
  app.add_option("--command-timeout", command_timeout,
                 "s without an operator command before a walk stops (lockstep test harnesses whose commands come on "
                 "the wall clock may need more)")
      ->capture_default_str();
  app.add_flag("--stand", stand, "stand up at start (as if the operator asked)");
  CLI11_PARSE(app, argc, argv);

  try {
    if (clock != "realtime" && clock != "lockstep") throw InputError("--clock", "must be realtime or lockstep");
    if (!(rate >= 400 && rate <= 1000)) throw InputError("--rate", "must be 400..1000 Hz");
    if (decimation < 1) throw InputError("--decimation", "must be at least 1");
    const bool lockstep = clock == "lockstep";
    const model::Robot robot = model::loadRobot(robot_path);
    const model::BusBudget budget = model::busBudget(robot.config, rate);
    if (!budget.ok) throw InputError(robot_path, budget.message);
    if (gaits_path.empty()) {
      const std::filesystem::path beside = std::filesystem::path(robot_path).parent_path().parent_path() / "gaits.yaml";
      if (std::filesystem::exists(beside)) gaits_path = beside.string();
    }
    std::vector<std::string> gait_names;
    std::unique_ptr<planning::GaitLibrary> gaits;
    std::unique_ptr<planning::Planner> planner;
    std::unique_ptr<planning::PlannerThread> planner_thread;
    if (!(command_timeout >= 0.05 && command_timeout <= 10))
      throw InputError("--command-timeout", "must be 0.05..10 s");
    ControllerOptions opt;
    opt.rate = rate;
    opt.safety.command_timeout = command_timeout;
    if (!gaits_path.empty()) {
      gaits = std::make_unique<planning::GaitLibrary>(planning::loadGaits(gaits_path, robot.config));
      for (const planning::Gait& g : gaits->gaits) gait_names.push_back(g.name);
      planner = std::make_unique<planning::Planner>(robot);
      // Real time: a plan later than two re-plan intervals is dropped. Lockstep: the planner runs
      // between periods, so every plan is on time by construction.
      planner_thread =
          std::make_unique<planning::PlannerThread>(*planner, 0.001, lockstep ? 1e9 : 2 * opt.replan_period);
    } else {
      std::fprintf(stderr, "pronk-controller: no gait library (--gaits): the robot will stand but not walk\n");
    }
    // Every plan as PRONK_PLAN, from the planner's side (its own LCM instance).
    std::unique_ptr<lcm::LCM> plan_lcm;
    if (planner_thread && lcm_url != "none") {
      plan_lcm = std::make_unique<lcm::LCM>(lcm_url);
      if (plan_lcm->good()) {
        lcm::LCM* out = plan_lcm.get();
        planner_thread->observe([out](const planning::Plan& p, const planning::PlannerInput& in) {
          const pronk_lcm::plan_t msg = planning::planMessage(p, in);
          out->publish("PRONK_PLAN", &msg);
        });
      }
    }
    RobotIo io(robot, bus, lockstep);
    Controller controller(robot, io, opt, gaits.get(), planner_thread.get());
    Telemetry telemetry(lcm_url, CommandLimits{}, gait_names, decimation);

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::string why;
    if (!controller.bringUp(bring_up_timeout, why)) {
      std::fprintf(stderr, "pronk-controller: bring-up failed: %s\n", why.c_str());
      return 1;
    }
    // The telemetry thread first, so it stays an ordinary thread: only the loop is real time.
    telemetry.start();
    if (planner_thread && !lockstep) planner_thread->start();
    if (!lockstep) realtimeSetup(cpu, priority);
    const long rss_start = residentKiB();
    std::printf("pronk-controller: running: %s on %s, %s at %.0f Hz, %d motors up\n", robot.config.name.c_str(),
                bus.c_str(), clock.c_str(), rate, robot.model.nj);
    std::fflush(stdout);

    const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / rate);
    Histogram compute, jitter;
    std::int64_t misses = 0, k = 0, stop_at = -1;
    std::uint64_t transitions = 0;
    const std::int64_t t0 = pronk::can::monotonicNs();
    std::int64_t next = t0;
    ReceivedCommand rc;
    if (stand) {
      OperatorCommand c;
      c.mode = CommandMode::kStand;
      controller.command(c, 0.0);
    }
    for (;; ++k) {
      std::int64_t wake;
      if (!lockstep) {
        const timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
        }
        wake = pronk::can::monotonicNs();
        jitter.add(static_cast<double>(wake - next) * 1e-3);
      } else {
        wake = pronk::can::monotonicNs();
      }
      // The controller's clock: the wake-up time since start (so a stall shows), or in lockstep the simulated time of
      // the state this tick reads (one period per SYNC), so both processes tell the same time.
      const double now_s =
          lockstep ? static_cast<double>(io.stats().periods + 1) / rate : static_cast<double>(wake - t0) * 1e-9;
      while (telemetry.takeCommand(rc)) {
        if (rc.accepted) controller.command(rc.command, now_s);
        if (rc.estop) controller.estop();
      }
      // Stop: damping for half a second, then the drivers leave motor mode.
      if ((g_stop || (duration > 0 && now_s >= duration)) && stop_at < 0) {
        controller.shutdown();
        stop_at = k + static_cast<std::int64_t>(0.5 * rate);
      }
      if (stop_at >= 0 && k >= stop_at) break;
      // Replies are in well before the next period; in lockstep the emulator may be slow.
      const std::int64_t reply_deadline =
          lockstep ? wake + static_cast<std::int64_t>(lockstep_timeout * 1e9) : next + period_ns / 2;
      controller.tick(now_s, reply_deadline);
      const std::int64_t done = pronk::can::monotonicNs();
      // Lockstep: the re-plan between periods (the emulator waits), so runs repeat exactly.
      if (planner_thread && lockstep) planner_thread->step();
      compute.add(static_cast<double>(done - wake) * 1e-3);
      if (!lockstep && done > next + period_ns) ++misses;

      TelemetryItem item;
      item.rec = controller.record();
      item.compute_us = static_cast<double>(done - wake) * 1e-3;
      item.wake_jitter_us = lockstep ? 0.0 : static_cast<double>(wake - next) * 1e-3;
      item.deadline_misses = misses;
      item.periods = k + 1;
      item.io = io.stats();
      if (controller.safety().transitions() != transitions) {
        transitions = controller.safety().transitions();
        item.has_transition = true;
        item.transition = controller.safety().transition(0);
      }
      telemetry.push(item);
      next += period_ns;
      if (!lockstep && pronk::can::monotonicNs() > next + 10 * period_ns)
        next = pronk::can::monotonicNs();  // fell far behind: resync
    }
    if (planner_thread) planner_thread->stop();
    io.sendSpecial(can::mit::Special::kExitMotorMode);
    io.collect(pronk::can::monotonicNs() + (lockstep ? static_cast<std::int64_t>(lockstep_timeout * 1e9) : period_ns));
    telemetry.stop();
    const long rss_end = residentKiB();
    std::printf(
        "pronk-controller: %lld periods, %lld deadline misses; compute p50 %.0f p99 %.0f max %.0f µs; wake jitter p50 "
        "%.0f p99 %.0f max %.0f µs; resident %ld KiB at start, %ld KiB at exit; %llu safety transitions (last: %s, "
        "%s); commands %llu accepted, %llu rejected, %llu clamped, %llu undecodable; telemetry dropped %llu\n",
        static_cast<long long>(k), static_cast<long long>(misses), compute.pct(0.5), compute.pct(0.99), compute.max_us,
        jitter.pct(0.5), jitter.pct(0.99), jitter.max_us, rss_start, rss_end,
        static_cast<unsigned long long>(controller.safety().transitions()), modeName(controller.safety().mode()),
        controller.safety().transition(0).reason, static_cast<unsigned long long>(telemetry.validator().accepted()),
        static_cast<unsigned long long>(telemetry.validator().rejectedTotal()),
        static_cast<unsigned long long>(telemetry.validator().clamped()),
        static_cast<unsigned long long>(telemetry.commandCounters().undecodable),
        static_cast<unsigned long long>(telemetry.dropped()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-controller: %s\n", e.what());
    return 2;
  }
}
