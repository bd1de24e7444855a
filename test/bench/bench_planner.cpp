// bench_planner: one re-plan (schedule and polygons, foothold QP, CoM SQP) on the a30, for a
// trot horizon of one gait cycle and for a flying trot, with each CoM solver; and the same
// with the joint-target knots (leg IK) on top. The re-plans run as in the planner thread:
// every 50 ms of plan time from the last plan's own prediction, warm-started from it, so the
// phases of the gait cycle are all sampled. Goals (the README's table): with joint targets median
// ≤ 1.5 ms, p99 ≤ 3 ms; against the horizon linear, and 2 cycles ≤ 2 ms.
#include <benchmark/benchmark.h>

#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"
#include "core/planning/planner.hpp"
#include "test/bench/latency.hpp"
#include "test/support/random_robot.hpp"

namespace {

using namespace pronk;
using namespace pronk::planning;

// What a run of re-plans did: counted over the plans that were valid.
struct ReplanCounts {
  int replans = 0, failures = 0, iterations = 0;
  double segments = 0.0;
  int valid() const { return replans - failures; }
};

// Re-plans as the planner thread makes them, on the a30 walking at 0.5 m/s: every 50 ms of plan
// time from the last plan's own prediction, warm-started from it.
ReplanCounts timeReplans(benchmark::State& state, const PlannerConfig& cfg, const char* gait_name) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  const GaitLibrary lib = loadGaits(test::sourceDir() + "/config/gaits.yaml");
  Planner planner(robot, cfg);
  PlannerInput in = standingInput(robot, *lib.find(gait_name));
  in.v_ref = Eigen::Vector2d(0.5, 0.0);
  in.v_com = Eigen::Vector3d(0.5, 0.0, 0.0);
  Plan plans[2];
  int cur = 0;
  planner.plan(in, nullptr, plans[cur]);
  ReplanCounts n;
  pronk::bench::timePerCall(state, [&] {
    const Plan& prev = plans[cur];
    const PlannerInput next = advanceAlongPlan(prev, in, 0.05);
    Plan& out = plans[1 - cur];
    planner.plan(next, &prev, out);
    if (out.valid) {
      cur = 1 - cur;
      in = next;
      n.iterations += out.info.iterations;
      n.segments += static_cast<double>(out.com.segments.size());
    } else {
      ++n.failures;
    }
    ++n.replans;
  });
  state.counters["failures"] = n.failures;
  return n;
}

const char* const kSolverNames[] = {"sqp", "sqp-dense", "slsqp"};  // comSolverKind's names

// Args: gait (trot, flying trot), solver (sqp, sqp-dense, slsqp), joint targets (no, yes).
void BM_Replan(benchmark::State& state) {
  const char* gait_name = state.range(0) == 0 ? "trot" : "flying_trot";
  PlannerConfig cfg;
  cfg.solver = comSolverKind(kSolverNames[state.range(1)]);
  if (state.range(2) == 0) cfg.knot_interval = 0.0;
  const ReplanCounts n = timeReplans(state, cfg, gait_name);
  state.counters["solver_iterations"] = n.replans > 0 ? static_cast<double>(n.iterations) / n.replans : 0.0;
  state.SetLabel(std::string(gait_name) + " " + kSolverNames[state.range(1)] +
                 (state.range(2) == 0 ? "" : " +joint targets"));
}
BENCHMARK(BM_Replan)
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({0, 2, 0})
    ->Args({1, 2, 0})
    ->Args({0, 0, 1})
    ->Args({1, 0, 1})
    ->Unit(benchmark::kMillisecond);

// The trot re-plan (no joint targets) against the horizon: Args = half gait cycles (0.5 to 4
// cycles) and the solver (sqp, sqp-dense), with the CoM segments it makes. The chain SQP's cost
// grows linearly in them, the dense one's with about their cube.
void BM_ReplanHorizon(benchmark::State& state) {
  PlannerConfig cfg;
  cfg.horizon_cycles = 0.5 * static_cast<double>(state.range(0));
  cfg.knot_interval = 0.0;
  cfg.solver = comSolverKind(kSolverNames[state.range(1)]);
  const ReplanCounts n = timeReplans(state, cfg, "trot");
  state.counters["com_segments"] = n.valid() > 0 ? n.segments / n.valid() : 0.0;
  state.SetLabel(std::string("trot ") + kSolverNames[state.range(1)] + ", " +
                 std::to_string(cfg.horizon_cycles).substr(0, 3) + " cycles");
}
BENCHMARK(BM_ReplanHorizon)->ArgsProduct({{1, 2, 4, 8}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
