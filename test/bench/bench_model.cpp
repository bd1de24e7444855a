// bench_model: the model work of one control tick on the 18-DoF a30 (issue goal: full update
// ≤ 5 µs median). Run: build/release/test/bench_model
#include <benchmark/benchmark.h>

#include <random>

#include "core/model/algorithms.hpp"
#include "core/model/robot_config.hpp"
#include "test/bench/latency.hpp"
#include "test/support/random_robot.hpp"

namespace {

using namespace pronk::model;

struct Fixture {
  Robot robot = loadRobot(pronk::test::robotConfigPath("a30"));
  Data data{robot.model};
  Eigen::VectorXd q, u, u_dot;
  Eigen::MatrixXd J_s{12, robot.model.nu};
  Eigen::Matrix<double, 12, 1> drift;
  Fixture() {
    std::mt19937 rng(42);
    q = pronk::test::randomConfiguration(robot.model, rng);
    u = pronk::test::randomVelocity(robot.model, rng);
    u_dot = pronk::test::randomVelocity(robot.model, rng);
  }
  // Kinematics of all frames, M, h, the four foot Jacobians and J̇u.
  void fullUpdate() {
    computeAll(robot.model, data, q, u);
    for (int l = 0; l < 4; ++l) {
      const int f = robot.config.legs[l].foot_frame;
      frameTranslationJacobian(robot.model, data, f, J_s.middleRows(3 * l, 3));
      drift.segment<3>(3 * l) = frameDrift(robot.model, data, f).head<3>();
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_FullUpdate(benchmark::State& state) {
  Fixture& f = fixture();
  pronk::bench::timePerCall(state, [&] {
    f.fullUpdate();
    benchmark::DoNotOptimize(f.J_s.data());
    benchmark::DoNotOptimize(f.data.M.data());
  });
}
BENCHMARK(BM_FullUpdate);

void BM_ForwardKinematicsWithVelocity(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    forwardKinematics(f.robot.model, f.data, f.q, f.u);
    benchmark::DoNotOptimize(f.data.p_WF.data());
  }
}
BENCHMARK(BM_ForwardKinematicsWithVelocity);

void BM_Crba(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(crba(f.robot.model, f.data, f.q).data());
}
BENCHMARK(BM_Crba);

void BM_Rnea(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(rnea(f.robot.model, f.data, f.q, f.u, f.u_dot).data());
}
BENCHMARK(BM_Rnea);

}  // namespace

BENCHMARK_MAIN();
