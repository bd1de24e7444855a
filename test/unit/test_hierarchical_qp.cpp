// The hierarchical QP against an independent computation and against its own promise: a lower
// level never changes what a higher one achieved.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include <eiquadprog/eiquadprog-fast.hpp>

#include "core/wbc/hierarchical_qp.hpp"
#include "test/support/alloc_counter.hpp"

namespace pronk::wbc {
namespace {

// Pseudo-inverse with a rank threshold: projected matrices have singular values at roundoff.
Eigen::MatrixXd pinv(const Eigen::MatrixXd& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(s.size());
  for (int i = 0; i < s.size(); ++i) {
    if (s[i] > 1e-9 * std::max(1.0, s[0])) inv[i] = 1.0 / s[i];
  }
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

Eigen::MatrixXd random(int r, int c, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < c; ++j) m(i, j) = n(rng);
  }
  return m;
}

// Equalities only: x_k = x_{k−1} + (A_k N_{k−1})⁺ (b_k − A_k x_{k−1}), N_k = N_{k−1}(I − (A_k N_{k−1})⁺ A_k N_{k−1}).
TEST(HierarchicalQp, EqualitiesMatchThePseudoInverseRecursion) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 12;
    const std::vector<int> rows{4, 5, 6, 3};  // 18 > 12 rows: the last levels are only partly met
    std::vector<LevelShape> shapes;
    for (int r : rows) shapes.push_back({r, 0});
    HierarchicalQp qp(n, shapes);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      Level& L = qp.levels()[k];
      L.A = random(rows[k], n, rng);
      if (k == 1) L.A.row(4) = L.A.row(0) + L.A.row(1);  // a rank-deficient level
      L.b = random(rows[k], 1, rng);
      const Eigen::MatrixXd AN = L.A * N;
      const Eigen::MatrixXd ANp = pinv(AN);
      x += ANp * (L.b - L.A * x);
      N = N * (Eigen::MatrixXd::Identity(n, n) - ANp * AN);
    }
    ASSERT_EQ(qp.solve(), QpStatus::kOk);
    EXPECT_LT((qp.x() - x).norm(), 1e-6 * (1.0 + x.norm())) << "trial " << trial;
  }
}

// Solving more levels never changes the residual of a level above (to 1e-9), inequalities included.
TEST(HierarchicalQp, LowerLevelsNeverDisturbHigherOnes) {
  std::mt19937 rng(2);
  int failed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 14;
    const std::vector<LevelShape> shapes{{3, 4}, {4, 0}, {0, 6}, {5, 2}, {6, 0}};
    HierarchicalQp qp(n, shapes);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      Level& L = qp.levels()[k];
      L.A = random(shapes[k].equalities, n, rng);
      L.b = random(shapes[k].equalities, 1, rng);
      L.D = random(shapes[k].inequalities, n, rng);
      L.f = random(shapes[k].inequalities, 1, rng).cwiseAbs();  // x = 0 satisfies them: feasible
    }
    std::vector<double> eq_residual(shapes.size());
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      qp.solve(static_cast<int>(k) + 1);
      const Level& L = qp.levels()[k];
      eq_residual[k] = (L.A * qp.x() - L.b).norm();
    }
    if (qp.solve() == QpStatus::kFailed) ++failed;
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const Level& L = qp.levels()[k];
      EXPECT_NEAR((L.A * qp.x() - L.b).norm(), eq_residual[k], 1e-9) << "trial " << trial << " level " << k;
      if (L.D.rows() > 0) {
        // To the retry's margin at a degenerate vertex (100 × feasibility_tolerance).
        EXPECT_LE((L.D * qp.x() - L.f - qp.slack(k)).maxCoeff(), 1.1e-7) << "trial " << trial << " level " << k;
      }
    }
  }
  // A failed level QP (a degenerate vertex) is rare and, above, harmless to the levels above.
  EXPECT_LE(failed, 1) << "of 300";
}

// A level whose inequalities contradict each other gets slacks; levels above keep theirs, and the
// solution violates the contradiction as little as possible (least squares of the slacks).
TEST(HierarchicalQp, InfeasibleInequalitiesAreSoftenedNotFatal) {
  const int n = 2;
  HierarchicalQp qp(n, {{1, 0}, {0, 2}, {1, 0}});
  qp.levels()[0].A << 1, 0;  // x0 = 1
  qp.levels()[0].b << 1;
  qp.levels()[1].D << 0, 1, 0, -1;  // x1 ≤ −1 and x1 ≥ 1: impossible
  qp.levels()[1].f << -1, -1;
  qp.levels()[2].A << 1, 1;  // x0 + x1 = 5: x1 is fixed by the level above
  qp.levels()[2].b << 5;
  EXPECT_EQ(qp.solve(), QpStatus::kSlackUsed);
  EXPECT_EQ(qp.levelStatus(1), QpStatus::kSlackUsed);
  EXPECT_NEAR(qp.x()[0], 1.0, 1e-8);  // what the level above achieved
  EXPECT_NEAR(qp.x()[1], 0.0, 1e-6);  // the middle between the two bounds
  EXPECT_NEAR(qp.slack(1).sum(), 2.0, 1e-6);
}

TEST(HierarchicalQp, InequalityBindsAndLeastNormOtherwise) {
  HierarchicalQp qp(3, {{2, 1}});
  Level& L = qp.levels()[0];
  L.A << 1, 0, 0, 0, 1, 0;  // x0 = 2, x1 = 3
  L.b << 2, 3;
  L.D << 0, 1, 0;  // x1 ≤ 1
  L.f << 1;
  // x1 ≤ 1 is a constraint of this same level: it holds, and x1 = 3 is met as well as it can be.
  ASSERT_EQ(qp.solve(), QpStatus::kOk);
  EXPECT_NEAR(qp.x()[0], 2.0, 1e-6);
  EXPECT_NEAR(qp.x()[1], 1.0, 1e-6);
  EXPECT_NEAR(qp.x()[2], 0.0, 1e-6);  // untouched by any task: least norm
}

TEST(HierarchicalQp, SolveAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  std::mt19937 rng(3);
  const std::vector<LevelShape> shapes{{6, 0}, {12, 0}, {0, 40}, {12, 0}, {12, 0}};
  HierarchicalQp qp(30, shapes);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    Level& L = qp.levels()[k];
    L.A = random(shapes[k].equalities, 30, rng);
    L.b = random(shapes[k].equalities, 1, rng);
    L.D = random(shapes[k].inequalities, 30, rng);
    L.f = random(shapes[k].inequalities, 1, rng).cwiseAbs();
  }
  qp.solve();
  test::AllocationScope scope;
  for (int k = 0; k < 5; ++k) qp.solve();
  // Rank-deficient levels leave other null-space sizes below them: those QPs exist already.
  qp.levels()[1].A.topRows(5).setZero();
  qp.solve();
  qp.levels()[0].A.setZero();
  qp.levels()[3].A.row(2) = qp.levels()[3].A.row(0);
  qp.solve();
  EXPECT_EQ(scope.count(), 0u);
}

// Every null-space size a level can meet: each rank of the levels above, down to no freedom left
// (where a level's inequalities can only be reported), gives the weighted-QP solution of the
// levels it is made of, solved independently.
TEST(HierarchicalQp, EveryRankOfTheLevelsAbove) {
  std::mt19937 rng(4);
  const int n = 8;
  for (int rank = 0; rank <= n; ++rank) {
    HierarchicalQp qp(n, {{n, 0}, {0, 3}, {n, 0}});
    Level& L0 = qp.levels()[0];
    L0.A.setZero();
    L0.A.topRows(rank) = random(rank, n, rng);
    L0.b = random(n, 1, rng);
    L0.b.tail(n - rank).setZero();
    Level& L1 = qp.levels()[1];
    L1.D = random(3, n, rng);
    L1.f = random(3, 1, rng).cwiseAbs();
    Level& L2 = qp.levels()[2];
    L2.A = Eigen::MatrixXd::Identity(n, n);
    L2.b = 3.0 * random(n, 1, rng);
    const QpStatus status = qp.solve();
    ASSERT_NE(status, QpStatus::kFailed) << "rank " << rank;
    const Eigen::VectorXd& x = qp.x();
    // Level 0 holds exactly (its rows are independent), level 1's inequalities hold or are
    // reported as slack.
    EXPECT_LT((L0.A * x - L0.b).norm(), 1e-7) << "rank " << rank;
    EXPECT_LE((L1.D * x - L1.f - qp.slack(1)).maxCoeff(), 1e-8) << "rank " << rank;
    if (rank == n) {
      EXPECT_LT((x - L0.A.colPivHouseholderQr().solve(L0.b)).norm(), 1e-7);
      continue;
    }
    // Otherwise x is the point of the affine set {L0 x = b0} nearest to b2 subject to level 1:
    // with x = x0 + N y, a small QP in y that eiquadprog solves directly in n − rank variables.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(L0.A, Eigen::ComputeFullV);
    const Eigen::MatrixXd N = svd.matrixV().rightCols(n - rank);
    const Eigen::VectorXd x0 = pinv(L0.A) * L0.b;
    // min ½‖x0 + N y − b2‖², −D N y + f − D x0 ≥ 0 (on the slack-shifted bounds).
    eiquadprog::solvers::EiquadprogFast solver;
    Eigen::MatrixXd H = N.transpose() * N;
    Eigen::VectorXd g = N.transpose() * (x0 - L2.b);
    Eigen::MatrixXd CE(0, n - rank);
    Eigen::VectorXd ce0(0);
    Eigen::MatrixXd CI = -L1.D * N;
    Eigen::VectorXd ci0 = L1.f + qp.slack(1) - L1.D * x0;
    Eigen::VectorXd y(n - rank);
    ASSERT_EQ(solver.solve_quadprog(H, g, CE, ce0, CI, ci0, y), eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL);
    EXPECT_LT((x - (x0 + N * y)).norm(), 1e-6) << "rank " << rank;
  }
}

}  // namespace
}  // namespace pronk::wbc
