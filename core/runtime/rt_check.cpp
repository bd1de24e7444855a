#include "core/runtime/rt_check.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/runtime/controller.hpp"
#include "firmware_if/can_bus.hpp"

namespace pronk::runtime {
namespace {

std::string firstLine(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\n')) line.pop_back();
  return line;
}

long long limit(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return 0;
  return r.rlim_cur == RLIM_INFINITY ? -1 : static_cast<long long>(r.rlim_cur);
}

// A kernel CPU list ("1-3,5") holds cpu.
bool inCpuList(const std::string& list, int cpu) {
  std::stringstream ss(list);
  std::string part;
  while (std::getline(ss, part, ',')) {
    int a = -1, b = -1;
    if (std::sscanf(part.c_str(), "%d-%d", &a, &b) == 2) {
      if (cpu >= a && cpu <= b) return true;
    } else if (std::sscanf(part.c_str(), "%d", &a) == 1 && a == cpu) {
      return true;
    }
  }
  return false;
}

std::string us(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}

}  // namespace

RtSystem probeSystem(const std::string& root) {
  RtSystem s;
  const std::string release = firstLine(root + "/proc/sys/kernel/osrelease");
  const std::string version = firstLine(root + "/proc/sys/kernel/version");
  s.kernel = release + " " + version;
  s.preempt_rt = firstLine(root + "/sys/kernel/realtime") == "1" || version.find("PREEMPT_RT") != std::string::npos;
  const std::filesystem::path cpus = root + "/sys/devices/system/cpu";
  s.cpus = 0;
  for (int k = 0; std::filesystem::exists(cpus / ("cpu" + std::to_string(k))); ++k) {
    ++s.cpus;
    const std::string g = firstLine((cpus / ("cpu" + std::to_string(k)) / "cpufreq/scaling_governor").string());
    if (!g.empty()) s.governors.push_back(g);
  }
  s.cpus = std::max(1, s.cpus);
  s.isolated = firstLine((cpus / "isolated").string());
  const std::string runtime = firstLine(root + "/proc/sys/kernel/sched_rt_runtime_us");
  const std::string period = firstLine(root + "/proc/sys/kernel/sched_rt_period_us");
  if (!runtime.empty()) s.rt_runtime_us = std::stol(runtime);
  if (!period.empty()) s.rt_period_us = std::stol(period);
  s.memlock_limit = limit(RLIMIT_MEMLOCK);
  s.rtprio_limit = static_cast<long>(limit(RLIMIT_RTPRIO));
  s.root = geteuid() == 0;
  return s;
}

JointReadings standingStill(const model::Robot& robot) {
  const int nj = robot.model.nj;
  JointReadings r;
  r.q = robot.config.nominal_joints;
  r.qd = Eigen::VectorXd::Zero(nj);
  r.tau = Eigen::VectorXd::Zero(nj);
  r.missed.assign(static_cast<std::size_t>(nj), 0);
  r.answered.assign(static_cast<std::size_t>(nj), 1);
  r.imu.f_B = Eigen::Vector3d(0, 0, 9.81);
  return r;
}

HeldStillHardware::HeldStillHardware(const model::Robot& robot) : r_(standingStill(robot)) {
  effort_.resize(robot.model.nj);
  for (int k = 0; k < robot.model.nj; ++k) effort_[k] = robot.config.joint_limits[static_cast<std::size_t>(k)].effort;
}

bool HeldStillHardware::read(std::int64_t) {
  r_.imu_fresh = true;
  ++stats_.periods;
  return true;
}

void HeldStillHardware::write(const std::vector<JointCommand>& c) {
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double tau = c[k].kp * (c[k].q_des - r_.q[i]) + c[k].kd * (c[k].qd_des - r_.qd[i]) + c[k].tau_ff;
    r_.tau[i] = std::clamp(tau, -effort_[i], effort_[i]);
  }
}

RtTiming measureLoop(const model::Robot& robot, double rate, double seconds, int cpu, int priority) {
  HeldStillHardware hw(robot);
  ControllerOptions opt = ControllerOptions::forRobot(robot);
  opt.rate = rate;
  Controller controller(robot, hw, opt);
  std::string why;
  controller.bringUp(1.0, why);
  controller.standAtStart();
  // The stand-up, untimed and as fast as it goes: STAND's tick (the whole-body controller) is the
  // one to time.
  const double dt = 1.0 / rate;
  double t = 0.0;
  for (long k = 0; k < std::lround((opt.stand_up_time + 0.5) * rate); ++k) controller.tick(t += dt, 0);

  RealTimeClock clock(rate, nullptr, 0.1, cpu, priority);
  clock.prepare();
  RtTiming out;
  out.period_us = 1e6 / rate;
  out.grants = clock.grants();
  LatencyHistogram jitter, compute;
  const long n = std::max(1L, std::lround(seconds * rate));
  long stand = 0;
  clock.start();
  for (long k = 0; k < n; ++k) {
    const std::int64_t wake = clock.wait();
    jitter.add(std::max(0.0, clock.jitterUs(wake)));
    controller.tick(t + clock.now(wake), clock.replyDeadline(wake));
    const std::int64_t done = can::monotonicNs();
    compute.add(static_cast<double>(done - wake) * 1e-3);
    if (clock.finish(done)) ++out.deadline_misses;
    if (controller.record().mode == Mode::kStand) ++stand;
  }
  out.periods = n;
  const double ps[3] = {0.5, 0.99, 0.999};
  for (int i = 0; i < 3; ++i) {
    out.jitter_us[i] = jitter.pct(ps[i]);
    out.compute_us[i] = compute.pct(ps[i]);
  }
  out.jitter_us[3] = jitter.max_us;
  out.compute_us[3] = compute.max_us;
  out.stand_fraction = static_cast<double>(stand) / static_cast<double>(n);
  return out;
}

RtVerdict judge(const RtSystem& s, const RtTiming& t, int cpu) {
  using L = RtFinding::Level;
  RtVerdict v;
  auto add = [&](L level, std::string what, std::string fix = "") {
    v.findings.push_back({level, std::move(what), std::move(fix)});
  };
  const std::string rights =
      "run as root, or give the binary the rights: sudo setcap cap_sys_nice,cap_ipc_lock+ep "
      "build/release/tools/pronk-controller, or limits for your user in /etc/security/limits.d/ "
      "(USER - rtprio 95 and USER - memlock unlimited; log in again)";
  if (s.preempt_rt) {
    add(L::kOk, "kernel " + s.kernel + ": PREEMPT_RT");
  } else {
    add(L::kFail, "kernel " + s.kernel + ": not PREEMPT_RT, so a wake-up can wait on the kernel for milliseconds",
        "install a PREEMPT_RT kernel and boot it (Debian: apt install linux-image-rt-amd64, or -rt-arm64); "
        "/sys/kernel/realtime then reads 1");
  }
  // A right the loop asked for: granted, or refused with the kernel's reason and the limit behind it.
  auto right = [&](bool granted, const std::string& ok, const std::string& refused, const std::string& error,
                   const std::string& limit, const std::string& cost) {
    if (granted) {
      add(L::kOk, ok);
    } else {
      add(L::kFail, refused + " (" + error + "; " + limit + "): " + cost, rights);
    }
  };
  right(t.grants.fifo, "SCHED_FIFO granted", "SCHED_FIFO refused", t.grants.fifo_error,
        "RLIMIT_RTPRIO " + std::to_string(s.rtprio_limit),
        "the loop runs at normal priority, behind every other process");
  right(t.grants.memory_locked, "memory locked (mlockall)", "mlockall refused", t.grants.mlock_error,
        "RLIMIT_MEMLOCK " + std::to_string(s.memlock_limit) + " bytes", "a page fault in the loop can stall it");
  if (s.rt_runtime_us >= 0) {
    add(L::kOk, "RT throttling on (" + std::to_string(s.rt_runtime_us) + " of every " + std::to_string(s.rt_period_us) +
                    " µs): harmless for a loop that sleeps every period");
  }
  const bool all_performance =
      !s.governors.empty() &&
      std::all_of(s.governors.begin(), s.governors.end(), [](const std::string& g) { return g == "performance"; });
  if (s.governors.empty()) {
    add(L::kWarn, "no CPU frequency governor here (no cpufreq: a virtual machine?): the host sets the clock",
        "on the robot's computer: the performance governor (sudo cpupower frequency-set -g performance)");
  } else if (all_performance) {
    add(L::kOk, "CPU governor performance on every CPU");
  } else {
    std::string list;
    for (const std::string& g : s.governors) list += (list.empty() ? "" : " ") + g;
    add(L::kWarn, "CPU governors: " + list + ": the clock changes under load, and the tick's time with it",
        "sudo cpupower frequency-set -g performance (Debian: linux-cpupower)");
  }
  const std::string last = std::to_string(s.cpus - 1);
  if (cpu >= 0 && !t.grants.cpu_pinned) {
    add(L::kFail, "CPU " + std::to_string(cpu) + " refused for the loop (" + t.grants.cpu_error + ")",
        "name a CPU this machine has (0.." + last + ")");
  } else if (cpu >= 0 && inCpuList(s.isolated, cpu)) {
    add(L::kOk, "the loop on CPU " + std::to_string(cpu) + ", isolated");
  } else if (s.isolated.empty()) {
    add(L::kWarn, "no isolated CPU: the loop shares its CPU with everything else",
        "boot with isolcpus=" + last + " nohz_full=" + last + " rcu_nocbs=" + last + " and run with --cpu " + last);
  } else {
    add(L::kWarn, "CPUs " + s.isolated + " are isolated but the loop is not on one of them",
        "run with --cpu N, N one of " + s.isolated);
  }
  // The replies are due half a period after the wake-up: jitter and compute share the other half.
  const double budget = t.period_us / 2;
  const double used = t.jitter_us[2] + t.compute_us[2];
  const std::string timing = "wake-up jitter " + us(t.jitter_us[2]) + " µs + compute " + us(t.compute_us[2]) +
                             " µs (p99.9) against the " + us(budget) + " µs left after the replies' half period";
  if (used <= budget) {
    add(L::kOk, timing);
  } else {
    add(L::kFail, timing,
        t.jitter_us[2] >= t.compute_us[2]
            ? "the jitter is the kernel's and the scheduler's: a PREEMPT_RT kernel, SCHED_FIFO, an isolated CPU"
            : "the tick is too slow for this CPU at this rate: a lower --rate (400..1000 Hz) or a faster computer");
  }
  if (t.deadline_misses > 0) {
    add(L::kFail,
        std::to_string(t.deadline_misses) + " of " + std::to_string(t.periods) +
            " periods ended after the next one was due (worst wake-up " + us(t.jitter_us[3]) + " µs late)",
        "each miss is a period the drivers' watchdog counts: the fixes above");
  }
  if (t.stand_fraction < 1.0) {
    add(L::kWarn, "the held-still robot left STAND for " + us(100 * (1 - t.stand_fraction)) +
                      " % of the timed ticks: those are not the STAND tick's times");
  }
  v.ready = std::none_of(v.findings.begin(), v.findings.end(), [](const RtFinding& f) { return f.level == L::kFail; });
  return v;
}

std::string formatReport(const RtSystem& s, const RtTiming& t, const RtVerdict& v) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line,
                "real-time check: %.0f Hz (period %.0f µs), %ld STAND ticks of a robot held still (no bus)\n",
                1e6 / t.period_us, t.period_us, t.periods);
  o << line;
  const char* row = "  %-15s p50 %6.0f  p99 %6.0f  p99.9 %6.0f  max %6.0f µs\n";
  std::snprintf(line, sizeof line, row, "wake-up jitter", t.jitter_us[0], t.jitter_us[1], t.jitter_us[2],
                t.jitter_us[3]);
  o << line;
  std::snprintf(line, sizeof line, row, "compute", t.compute_us[0], t.compute_us[1], t.compute_us[2],
                t.compute_us[3]);
  o << line;
  std::snprintf(line, sizeof line, "  deadline misses %ld of %ld; %d CPUs\n", t.deadline_misses, t.periods, s.cpus);
  o << line;
  int failures = 0;
  for (const RtFinding& f : v.findings) {
    const char* tag = f.level == RtFinding::Level::kOk ? "ok  " : f.level == RtFinding::Level::kWarn ? "WARN" : "FAIL";
    failures += f.level == RtFinding::Level::kFail;
    o << "  " << tag << "  " << f.what << "\n";
    if (!f.fix.empty()) o << "        -> " << f.fix << "\n";
  }
  if (v.ready) {
    o << "verdict: ready for a robot (no FAIL above; mind the WARN lines)\n";
  } else {
    o << "verdict: NOT READY for a robot: " << failures << " FAIL line" << (failures == 1 ? "" : "s")
      << " above, each with what to change\n";
  }
  return o.str();
}

}  // namespace pronk::runtime
