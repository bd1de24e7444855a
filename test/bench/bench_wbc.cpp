// bench_wbc: one whole-body-control tick (model update, all five levels, torques, commands) on
// the a30: four stance feet (30 variables) and two (24). Goal: median ≤ 30 µs, p99 ≤ 60 µs.
#include <benchmark/benchmark.h>

#include "core/model/algorithms.hpp"
#include "core/wbc/whole_body_controller.hpp"
#include "test/bench/latency.hpp"
#include "test/support/random_robot.hpp"

namespace {

using namespace pronk;

void BM_WbcTick(benchmark::State& state) {
  const int stance_feet = static_cast<int>(state.range(0));
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  wbc::WholeBodyController controller(robot, wbc::WbcGains{});
  const Eigen::VectorXd q = robot.nominalConfiguration();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(robot.model.nu);
  u[0] = 0.3;  // trotting forward, yawing a little
  u[5] = 0.2;
  model::Data d(robot.model);
  model::forwardKinematics(robot.model, d, q);
  wbc::WbcReference ref;
  ref.p_WB = q.head<3>() + Eigen::Vector3d(0.01, 0.0, 0.005);
  ref.v_WB = {0.3, 0.0, 0.0};
  for (int f = 0; f < 4; ++f) {
    ref.p_foot[f] = d.p_WF[robot.config.legs[f].foot_frame] + Eigen::Vector3d(0.02, 0, 0.05);
    ref.v_foot[f] = {0.6, 0.0, 0.2};
  }
  if (stance_feet == 2) ref.stance = {true, false, false, true};  // a trot's diagonal pair
  pronk::bench::timePerCall(state, [&] {
    const auto& out = controller.update(q, u, ref);
    benchmark::DoNotOptimize(out.tau.data());
  });
  state.counters["variables"] = controller.variables(stance_feet);
}
BENCHMARK(BM_WbcTick)->Arg(4)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
