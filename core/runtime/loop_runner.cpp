#include "core/runtime/loop_runner.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "firmware_if/can_bus.hpp"

namespace pronk::runtime {

void LatencyHistogram::add(double us) {
  bins[static_cast<std::size_t>(std::clamp(us, 0.0, 20000.0))]++;
  ++n;
  max_us = std::max(max_us, us);
}

double LatencyHistogram::pct(double p) const {
  std::uint64_t acc = 0;
  for (std::size_t i = 0; i < bins.size(); ++i)
    if ((acc += bins[i]) >= static_cast<std::uint64_t>(p * static_cast<double>(n))) return static_cast<double>(i);
  return max_us;
}

namespace {

// VmLck of /proc/self/status: the memory the kernel holds locked for this process.
long lockedKiB() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "VmLck: %ld kB", &kib) == 1) break;
  }
  std::fclose(f);
  return kib;
}

}  // namespace

// Each step that is not permitted says so once and the loop runs without it.
void RealTimeClock::prepare() {
  // The planner (and the telemetry) threads start before SCHED_FIFO is asked for, so they stay
  // ordinary threads: only the loop is real time.
  if (planner_ != nullptr) planner_->start(plan_deadline_);
  grants_ = RealTimeGrants{};
  grants_.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!grants_.memory_locked) {
    grants_.mlock_error = std::strerror(errno);
  } else if (lockedKiB() == 0) {
    // A sanitizer's mlockall returns 0 and locks nothing: what counts is what the kernel says.
    grants_.memory_locked = false;
    grants_.mlock_error = "it returned 0, but the kernel reports 0 kB locked (a sanitizer build?)";
  }
  if (!grants_.memory_locked) {
    std::fprintf(stderr, "pronk-controller: warning: mlockall failed (%s): pages may fault in the loop\n",
                 grants_.mlock_error.c_str());
  }
  sched_param sp{};
  sp.sched_priority = priority_;
  grants_.fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
  if (!grants_.fifo) {
    grants_.fifo_error = std::strerror(errno);
    std::fprintf(stderr,
                 "pronk-controller: warning: SCHED_FIFO %d refused (%s): running at normal priority "
                 "(needs root or CAP_SYS_NICE / an rtprio limit)\n",
                 priority_, grants_.fifo_error.c_str());
  }
  if (cpu_ >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu_, &set);
    grants_.cpu_pinned = sched_setaffinity(0, sizeof(set), &set) == 0;
    if (!grants_.cpu_pinned) {
      grants_.cpu_error = std::strerror(errno);
      std::fprintf(stderr, "pronk-controller: warning: CPU affinity %d refused (%s)\n", cpu_,
                   grants_.cpu_error.c_str());
    }
  }
}

void RealTimeClock::start() {
  t0_ = can::monotonicNs();
  next_ = t0_;
}

std::int64_t RealTimeClock::wait() {
  const timespec ts{static_cast<time_t>(next_ / 1000000000), static_cast<long>(next_ % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  return can::monotonicNs();
}

bool RealTimeClock::finish(std::int64_t done_ns) {
  const bool missed = done_ns > next_ + period_ns_;
  next_ += period_ns_;
  if (can::monotonicNs() > next_ + 10 * period_ns_) next_ = can::monotonicNs();  // fell far behind: resync
  return missed;
}

std::int64_t LockstepClock::wait() {
  return can::monotonicNs();
}

bool LockstepClock::finish(std::int64_t) {
  if (planner_ != nullptr) planner_->step();
  return false;
}

LoopRunner::LoopRunner(Controller& controller, Telemetry& telemetry, LoopClock& clock, double rate, double duration,
                       double shutdown_s)
    : controller_(controller),
      telemetry_(telemetry),
      clock_(clock),
      rate_(rate),
      duration_(duration),
      shutdown_s_(shutdown_s) {}

void LoopRunner::run(const std::atomic<bool>& stop) {
  std::int64_t stop_at = -1;
  std::uint64_t transitions = controller_.safety().transitions();
  ReceivedCommand rc;
  // The commands taken this period, answered once it has run (the queue holds fewer than this).
  std::array<CommandAck, 32> acks;
  // Commands that name a later period, until it comes (more stay in the telemetry's queue).
  CommandSchedule schedule(static_cast<std::int64_t>(telemetry_.validator().limits().max_ahead * 1e6));
  clock_.start();
  for (std::int64_t k = 0;; ++k) {
    const std::int64_t wake = clock_.wait();
    const double jitter_us = clock_.jitterUs(wake);
    timing_.jitter.add(jitter_us);
    const double now_s = clock_.now(wake);
    std::size_t n_acks = 0;
    const auto take = [&](const ReceivedCommand& c) {
      if (c.accepted) controller_.command(c.command, now_s);
      if (c.estop) controller_.estop();  // after the command: a reset in the same message undoes nothing
      if (n_acks == acks.size()) return;
      CommandAck& a = acks[n_acks++];
      a = CommandAck{};
      a.sender = c.sender;
      a.sequence = c.sequence;
      a.accepted = c.accepted;
      a.rejection = c.rejection;
      a.estop = c.estop;
      a.clamped = c.clamped;
      a.taken = c.command;
      a.asked_motion = c.accepted && (c.command.v_x != 0 || c.command.v_y != 0 || c.command.yaw_rate != 0);
    };
    // Every command in arrival order, each in the period it names (CommandSchedule).
    const auto now_us = static_cast<std::int64_t>(std::llround(now_s * 1e6));
    bool estop_now = false;
    while (!schedule.full() && telemetry_.takeCommand(rc)) {
      schedule.add(rc, now_us, estop_now);
      if (estop_now) controller_.estop();
    }
    while (schedule.takeDue(now_us, rc)) take(rc);
    // Stop: damping for a while, then the loop ends (the caller takes the drivers out of motor mode).
    if ((stop || (duration_ > 0 && now_s >= duration_)) && stop_at < 0) {
      controller_.shutdown();
      stop_at = k + static_cast<std::int64_t>(shutdown_s_ * rate_);
    }
    if (stop_at >= 0 && k >= stop_at) break;
    controller_.tick(now_s, clock_.replyDeadline(wake));
    for (std::size_t i = 0; i < n_acks; ++i) {
      CommandAck& a = acks[i];
      a.time = now_s;
      a.mode = controller_.record().mode;
      a.gait = controller_.motion().gait;
      // The period's refusal answers the commands that asked for a mode change (or a reset).
      if (a.accepted && a.taken.mode != CommandMode::kKeep) a.refusal = controller_.safety().refusal();
      a.walk_pending = a.accepted && a.taken.mode == CommandMode::kWalk && controller_.safety().walkPending();
      telemetry_.acknowledge(a);
    }
    const std::int64_t done = can::monotonicNs();
    const double compute_us = static_cast<double>(done - wake) * 1e-3;
    if (clock_.finish(done)) ++timing_.deadline_misses;
    timing_.compute.add(compute_us);
    timing_.periods = k + 1;

    TelemetryItem item;
    item.rec = controller_.record();
    item.compute_us = compute_us;
    item.wake_jitter_us = jitter_us;
    item.deadline_misses = timing_.deadline_misses;
    item.periods = timing_.periods;
    item.io = controller_.io().stats();
    item.commands_refused = controller_.safety().refusedRequests();
    if (controller_.safety().transitions() != transitions) {
      transitions = controller_.safety().transitions();
      item.has_transition = true;
      item.transition = controller_.safety().transition(0);
    }
    telemetry_.push(item);
  }
}

}  // namespace pronk::runtime
