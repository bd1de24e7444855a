// The control loop around Controller::tick. The clock is a policy:
//   RealTimeClock  absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep, TIMER_ABSTIME); the
//                  controller's time is the wake-up time since start, so a stall shows; the
//                  replies are due half a period after the wake-up; a period that ends after
//                  the next one should have begun is a deadline miss
//   LockstepClock  the emulator paces: the controller's time is the simulated time of the state
//                  this tick reads (one period per SYNC, so both processes tell the same time),
//                  replies may take the emulator's time, and the re-plan runs between periods
//                  (the emulator waits), so a run repeats
// Each period the runner hands the operator's commands to the controller, ticks it, and pushes
// the tick's record to telemetry; a stop request damps for half a second, then ends the loop.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/planner_thread.hpp"
#include "core/runtime/controller.hpp"
#include "core/runtime/telemetry.hpp"

namespace pronk::runtime {

// Latency in 1 µs bins up to 20 ms: percentiles of an indefinite run in fixed memory.
struct LatencyHistogram {
  std::vector<std::uint64_t> bins = std::vector<std::uint64_t>(20001, 0);
  std::uint64_t n = 0;
  double max_us = 0.0;
  void add(double us);
  double pct(double p) const;
};

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  // Before the loop (its resident memory is measured after this): real time starts the planner
  // thread and asks for memory locking, SCHED_FIFO and a CPU of its own.
  virtual void prepare() {}
  virtual void start() {}  // the loop begins now
  // Waits for the next period; returns the wake-up time (CLOCK_MONOTONIC ns).
  virtual std::int64_t wait() = 0;
  virtual double now(std::int64_t wake) const = 0;                  // the controller's clock, s
  virtual std::int64_t replyDeadline(std::int64_t wake) const = 0;  // ns
  // The period's work is done (at done_ns); returns true if it missed its deadline.
  virtual bool finish(std::int64_t done_ns) = 0;
  virtual double jitterUs(std::int64_t wake) const = 0;
};

// What RealTimeClock::prepare asked for and got; each error says why not.
struct RealTimeGrants {
  bool memory_locked = false, fifo = false, cpu_pinned = false;
  std::string mlock_error, fifo_error, cpu_error;
};

class RealTimeClock final : public LoopClock {
 public:
  // planner: started in prepare() (or null), dropping a plan later than plan_deadline s after
  // its state; cpu: the loop's CPU (−1: any); priority: SCHED_FIFO's.
  RealTimeClock(double rate, planning::PlannerThread* planner = nullptr, double plan_deadline = 0.1, int cpu = -1,
                int priority = 80)
      : period_ns_(static_cast<std::int64_t>(1e9 / rate)),
        planner_(planner),
        plan_deadline_(plan_deadline),
        cpu_(cpu),
        priority_(priority) {}
  void prepare() override;
  void start() override;
  std::int64_t wait() override;
  double now(std::int64_t wake) const override { return static_cast<double>(wake - t0_) * 1e-9; }
  std::int64_t replyDeadline(std::int64_t) const override { return next_ + period_ns_ / 2; }
  bool finish(std::int64_t done_ns) override;
  double jitterUs(std::int64_t wake) const override { return static_cast<double>(wake - next_) * 1e-3; }
  const RealTimeGrants& grants() const { return grants_; }

 private:
  RealTimeGrants grants_;
  std::int64_t period_ns_, t0_ = 0, next_ = 0;
  planning::PlannerThread* planner_;
  double plan_deadline_;
  int cpu_, priority_;
};

class LockstepClock final : public LoopClock {
 public:
  // timeout: wall s to wait for a period's replies; planner: re-planned between periods (or null).
  LockstepClock(double rate, const HardwareInterface& io, double timeout, planning::PlannerThread* planner)
      : rate_(rate), io_(io), timeout_ns_(static_cast<std::int64_t>(timeout * 1e9)), planner_(planner) {}
  std::int64_t wait() override;
  double now(std::int64_t) const override { return static_cast<double>(io_.stats().periods + 1) / rate_; }
  std::int64_t replyDeadline(std::int64_t wake) const override { return wake + timeout_ns_; }
  bool finish(std::int64_t done_ns) override;
  double jitterUs(std::int64_t) const override { return 0.0; }

 private:
  double rate_;
  const HardwareInterface& io_;
  std::int64_t timeout_ns_;
  planning::PlannerThread* planner_;
};

struct LoopTiming {
  LatencyHistogram compute, jitter;
  std::int64_t periods = 0, deadline_misses = 0;
};

class LoopRunner {
 public:
  // duration: s of controller time to run (0: until stop); shutdown_s: damping before the end.
  LoopRunner(Controller& controller, Telemetry& telemetry, LoopClock& clock, double rate, double duration,
             double shutdown_s = 0.5);
  void run(const std::atomic<bool>& stop);
  const LoopTiming& timing() const { return timing_; }

 private:
  Controller& controller_;
  Telemetry& telemetry_;
  LoopClock& clock_;
  double rate_, duration_, shutdown_s_;
  LoopTiming timing_;
};

}  // namespace pronk::runtime
