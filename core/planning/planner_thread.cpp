#include "core/planning/planner_thread.hpp"

#include <chrono>

namespace pronk::planning {
namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

PlannerThread::PlannerThread(Planner& planner, double period) : planner_(planner), period_(period) {}

PlannerThread::~PlannerThread() {
  stop();
}

void PlannerThread::start(double deadline) {
  if (thread_.joinable()) return;
  deadline_ = deadline;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void PlannerThread::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void PlannerThread::submit(const PlannerInput& input) {
  Input& slot = inputs_.writeSlot();
  slot.in = input;
  slot.submitted_ns = nowNs();
  inputs_.publish();
}

const Plan* PlannerThread::latest() {
  if (plans_.update()) have_plan_ = true;
  return have_plan_ ? &plans_.read() : nullptr;
}

bool PlannerThread::step(double deadline) {
  if (!inputs_.update()) return false;
  const Input& input = inputs_.read();
  const Plan* previous = plans_.hasPublished() ? &plans_.lastPublished() : nullptr;
  Plan& out = plans_.writeSlot();
  planner_.plan(input.in, previous, out);
  if (!out.valid) {
    failed_.fetch_add(1, std::memory_order_relaxed);
  } else if (deadline >= 0.0 && (nowNs() - input.submitted_ns) * 1e-9 > deadline) {
    late_.fetch_add(1, std::memory_order_relaxed);
  } else {
    plans_.publish();
    published_.fetch_add(1, std::memory_order_relaxed);
    if (observer_) observer_(plans_.lastPublished(), input.in);
  }
  return true;
}

void PlannerThread::run() {
  auto next = std::chrono::steady_clock::now();
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(period_ * 1e9));
  while (!stop_.load(std::memory_order_relaxed)) {
    step(deadline_);
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // overran: start again from now rather than catch up
    std::this_thread::sleep_until(next);
  }
}

PlannerThreadStats PlannerThread::stats() const {
  return {published_.load(), failed_.load(), late_.load()};
}

}  // namespace pronk::planning
