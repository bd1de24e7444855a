// The real-time check (pronk-controller --rt-check): is this machine fit to run the loop on a
// robot? Three parts, each usable alone:
//   probeSystem  what the kernel and the process's rights allow: PREEMPT_RT, the CPU frequency
//                governors, isolated CPUs, RT throttling, the memory-lock and RT-priority limits
//   measureLoop  the loop's own timing: the real-time clock (SCHED_FIFO, mlockall, a CPU of its
//                own, as the controller asks for them) around the controller's STAND tick on a
//                robot held still (HeldStillHardware: no bus, nothing moves), for N seconds
//   judge        a verdict from both, each finding with what to change
// The budget comes from the loop: replies are due half a period after the wake-up
// (RealTimeClock::replyDeadline), so wake-up jitter plus the tick's compute must fit in the other
// half, and a tick that ends after the next wake-up is a deadline miss.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/model/robot_config.hpp"
#include "core/runtime/hardware_interface.hpp"
#include "core/runtime/loop_runner.hpp"

namespace pronk::runtime {

struct RtSystem {
  std::string kernel;           // release and version, as uname gives them
  bool preempt_rt = false;      // /sys/kernel/realtime, or PREEMPT_RT in the version
  std::vector<std::string> governors;  // per CPU; empty: no cpufreq (a virtual machine, mostly)
  std::string isolated;         // /sys/devices/system/cpu/isolated ("" none)
  long rt_runtime_us = -1;      // /proc/sys/kernel/sched_rt_runtime_us; -1: no throttling
  long rt_period_us = 1000000;  // /proc/sys/kernel/sched_rt_period_us
  long long memlock_limit = 0;  // RLIMIT_MEMLOCK soft, bytes; −1 unlimited
  long rtprio_limit = 0;        // RLIMIT_RTPRIO soft; −1 unlimited
  bool root = false;            // effective uid 0 (every right is granted)
  int cpus = 1;
};

// root: a directory standing for / (tests give a fake /sys and /proc); "" the machine's own.
RtSystem probeSystem(const std::string& root = "");

// The readings of a robot standing still at its nominal stance: every joint answered at its
// nominal angle, at rest, no torque; the IMU level, feeling gravity.
JointReadings standingStill(const model::Robot& robot);

// A robot held still at its nominal stance: every driver answers with the nominal joints and the
// torque its command asks there, the IMU feels gravity. For timing the tick without a bus.
class HeldStillHardware final : public HardwareInterface {
 public:
  explicit HeldStillHardware(const model::Robot& robot);
  bool read(std::int64_t deadline_ns) override;
  void sendSpecial(can::mit::Special) override {}
  void write(const std::vector<JointCommand>& commands) override;
  void closePeriod() override {}
  const JointReadings& readings() const override { return r_; }
  const IoStats& stats() const override { return stats_; }

 private:
  JointReadings r_;
  IoStats stats_;
  Eigen::VectorXd effort_;
};

struct RtTiming {
  double period_us = 0.0;
  long periods = 0, deadline_misses = 0;
  double jitter_us[4] = {};   // p50, p99, p99.9, max: wake-up after the deadline
  double compute_us[4] = {};  // the same for the tick
  RealTimeGrants grants;        // what the loop asked for and got
  double stand_fraction = 0.0;  // of the timed ticks, those in STAND
};

// Stands the held-still robot up (not timed), then times `seconds` of STAND ticks at `rate`.
// cpu: the loop's CPU (−1 any); priority: SCHED_FIFO's.
RtTiming measureLoop(const model::Robot& robot, double rate, double seconds, int cpu, int priority);

struct RtFinding {
  enum class Level { kOk, kWarn, kFail } level = Level::kOk;
  std::string what;  // what was found
  std::string fix;   // what to change ("" for ok)
};

struct RtVerdict {
  std::vector<RtFinding> findings;
  bool ready = false;  // no finding failed
};

RtVerdict judge(const RtSystem& system, const RtTiming& timing, int cpu);

// The report as pronk-controller prints it.
std::string formatReport(const RtSystem& system, const RtTiming& timing, const RtVerdict& verdict);

}  // namespace pronk::runtime
