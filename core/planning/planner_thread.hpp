// The planner beside the control loop (docs/architecture.md, threads). The loop hands the planner
// its latest state and command and takes the newest good plan; neither side ever waits for the
// other: each hand-off is a triple buffer (one writer, one reader, three slots, one atomic).
// A plan that fails, or (on the thread) arrives later than the deadline after the state it was
// made from, is dropped and the last good plan stays in force. Stepped between the loop's periods
// instead (lockstep), every plan is on time by construction.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

#include "core/common/triple_buffer.hpp"
#include "core/planning/plan_source.hpp"
#include "core/planning/planner.hpp"

namespace pronk::planning {

using pronk::TripleBuffer;

struct PlannerThreadStats {
  std::uint64_t published = 0, failed = 0, late = 0;
};

class PlannerThread final : public PlanSource {
 public:
  // period: how often the thread looks for a new input, s (the loop submits one every re-plan
  // interval τ, so a period well below τ re-plans soon after each submission).
  PlannerThread(Planner& planner, double period);
  ~PlannerThread();
  PlannerThread(const PlannerThread&) = delete;
  PlannerThread& operator=(const PlannerThread&) = delete;

  // Called on the planner's side after each plan is published (telemetry); set before start().
  using PlanObserver = std::function<void(const Plan&, const PlannerInput&)>;
  void observe(PlanObserver f) { observer_ = std::move(f); }

  // The thread re-plans every period from the newest input; a plan older than deadline s (from
  // its input's submission) when done is dropped.
  void start(double deadline);
  void stop();

  // Control-loop side: no waiting, no allocation.
  void submit(const PlannerInput& input) override;
  const Plan* latest() override;  // the newest good plan, or nullptr before the first

  // A lockstep caller instead of start(): one re-plan from the newest input, between periods.
  // False if there was no new input.
  bool step() { return step(-1.0); }

  PlannerThreadStats stats() const;
  const Planner& planner() const { return planner_; }

 private:
  struct Input {
    PlannerInput in;
    std::int64_t submitted_ns = 0;
  };
  bool step(double deadline);  // deadline < 0: none
  void run();

  Planner& planner_;
  double period_, deadline_ = -1.0;
  TripleBuffer<Input> inputs_;
  TripleBuffer<Plan> plans_;
  bool have_plan_ = false;  // reader side
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> published_{0}, failed_{0}, late_{0};
  PlanObserver observer_;
  std::thread thread_;
};

}  // namespace pronk::planning
