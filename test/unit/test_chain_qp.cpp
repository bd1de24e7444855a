// The chain QP's interior-point solution against an independent one: the same problem written
// out dense and solved by eiquadprog's active-set method.
#include <gtest/gtest.h>

#include <eiquadprog/eiquadprog-fast.hpp>

#include <Eigen/Cholesky>
#include <random>

#include "core/planning/chain_qp.hpp"

namespace pronk::planning {
namespace {

struct Dense {
  Eigen::MatrixXd P, C;
  Eigen::VectorXd q, d;
};

// A random chain: block sizes 0..5, a border of `border`, link costs MᵀM + 0.1 I (so the whole
// cost is positive definite), rows through a strictly feasible point, some on the border alone.
// The same problem is written dense alongside.
Dense randomChain(std::mt19937& rng, int blocks, int border, ChainQp& qp) {
  std::uniform_int_distribution<int> size(0, 5);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<int> sizes(blocks);
  for (int& s : sizes) s = size(rng);
  sizes.front() = std::max(sizes.front(), 1);
  qp.reset(sizes, border);
  const int n = qp.size();
  Dense D;
  D.P.setZero(n, n);
  D.q.setZero(n);
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> rhs;
  const Eigen::VectorXd feasible = Eigen::VectorXd::NullaryExpr(n, [&] { return n01(rng); });
  for (int k = 0; k < qp.links(); ++k) {
    const int m = qp.linkSize(k), o = qp.offset(k);
    const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(m, m, [&] { return n01(rng); });
    const Eigen::MatrixXd Pk = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(m, m);
    const Eigen::VectorXd qk = Eigen::VectorXd::NullaryExpr(m, [&] { return 3.0 * n01(rng); });
    qp.addLinkCost(k, Pk, qk);
    D.P.block(o, o, m, m) += Pk;
    D.q.segment(o, m) += qk;
    for (int r = 0; r < 2 * m; ++r) {
      const Eigen::VectorXd a = Eigen::VectorXd::NullaryExpr(m, [&] { return n01(rng); });
      const int b = border > 0 && u01(rng) < 0.5 ? static_cast<int>(u01(rng) * border) : -1;
      const double c = b >= 0 ? -1.0 - u01(rng) : 0.0;
      Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
      row.segment(o, m) = a;
      if (b >= 0) row[qp.borderOffset() + b] = c;
      const double dd = row.dot(feasible) + 0.5 * u01(rng);
      qp.addRow(k, a, b, c, dd);
      rows.push_back(row);
      rhs.push_back(dd);
    }
  }
  for (int i = 0; i < border; ++i) {
    const double p = 0.5 + u01(rng), q = n01(rng);
    qp.addBorderCost(i, p, q);
    D.P(qp.borderOffset() + i, qp.borderOffset() + i) += p;
    D.q[qp.borderOffset() + i] += q;
    Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
    row[qp.borderOffset() + i] = -1.0;  // b_i ≥ 0
    qp.addRow(-1, Eigen::VectorXd(), i, -1.0, 0.0);
    rows.push_back(row);
    rhs.push_back(0.0);
  }
  D.C.resize(static_cast<Eigen::Index>(rows.size()), n);
  D.d.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    D.C.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    D.d[static_cast<Eigen::Index>(i)] = rhs[i];
  }
  return D;
}

Eigen::VectorXd solveDense(const Dense& D) {
  eiquadprog::solvers::EiquadprogFast qp;
  const int n = static_cast<int>(D.P.rows()), m = static_cast<int>(D.C.rows());
  qp.reset(n, 0, m);
  Eigen::MatrixXd P = D.P, CE(0, n);
  Eigen::VectorXd q = D.q, ce(0), x(n);
  const Eigen::MatrixXd CI = -D.C;  // eiquadprog: CI x + ci0 ≥ 0
  const Eigen::VectorXd ci = D.d;
  EXPECT_EQ(qp.solve_quadprog(P, q, CE, ce, CI, ci, x), eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL);
  return x;
}

TEST(ChainQp, MatchesADenseActiveSetSolutionOnRandomChains) {
  std::mt19937 rng(7);
  int active_total = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    ChainQp qp;
    const Dense D = randomChain(rng, 2 + trial % 9, trial % 4, qp);
    Eigen::VectorXd x;
    const ChainQp::Info info = qp.solve(x);
    ASSERT_TRUE(info.ok) << "primal " << info.primal << " dual " << info.dual << " gap " << info.gap;
    EXPECT_LT(info.iterations, 40);
    const Eigen::VectorXd ref = solveDense(D);
    EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
    EXPECT_LE((D.C * x - D.d).maxCoeff(), 1e-8);
    active_total += static_cast<int>(((D.C * ref - D.d).array() > -1e-9).count());
    // Started again from its solution: the same solution, in fewer iterations.
    ChainQp::Options warm;
    warm.warm_start = true;
    Eigen::VectorXd xw = x;
    const ChainQp::Info iw = qp.solve(xw, warm);
    ASSERT_TRUE(iw.ok);
    EXPECT_LT(iw.iterations, info.iterations);
    EXPECT_LT((xw - ref).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_GT(active_total, 60);  // the rows bind: these are not unconstrained minima
}

TEST(ChainQp, WithoutRowsItIsTheCostsMinimum) {
  std::mt19937 rng(3);
  ChainQp qp;
  Dense D = randomChain(rng, 8, 2, qp);
  Eigen::VectorXd x;
  qp.costMinimum(x);
  const Eigen::VectorXd ref = D.P.llt().solve(-D.q);
  EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
}

// The SQP's use: constant rows marked fixed, rows added over them, solved, dropped again.
TEST(ChainQp, RowsAddedOverTheFixedOnesAreDroppedWithThem) {
  std::mt19937 rng(11);
  ChainQp qp;
  const Dense D = randomChain(rng, 6, 1, qp);
  qp.markRowsFixed();
  const Eigen::VectorXd plain = solveDense(D);
  // Rows that cut the plain solution off: each link's variables pushed down in sum, or the
  // border variable (≥ 0, costed) taking it up, so the rows can always be met.
  Dense more = D;
  const int extra = qp.links();
  more.C.conservativeResize(D.C.rows() + extra, Eigen::NoChange);
  more.d.conservativeResize(D.d.rows() + extra);
  for (int k = 0; k < extra; ++k) {
    const Eigen::VectorXd a = Eigen::VectorXd::Ones(qp.linkSize(k));
    const double dd = a.dot(plain.segment(qp.offset(k), qp.linkSize(k))) - plain[qp.borderOffset()] - 0.5;
    qp.addRow(k, a, 0, -1.0, dd);
    more.C.row(D.C.rows() + k).setZero();
    more.C.row(D.C.rows() + k).segment(qp.offset(k), qp.linkSize(k)) = a.transpose();
    more.C(D.C.rows() + k, qp.borderOffset()) = -1.0;
    more.d[D.d.rows() + k] = dd;
  }
  Eigen::VectorXd x;
  for (int round = 0; round < 2; ++round) {
    ASSERT_TRUE(qp.solve(x).ok);
    const Eigen::VectorXd ref = solveDense(more);
    EXPECT_GT((ref - plain).norm(), 1e-3);
    // The stopping rule's promise: the cost within 1e-9 of the optimum's, the rows met. Here the
    // cost is flat enough that this leaves x some 1e-4 from eiquadprog's.
    const double f = 0.5 * x.dot(more.P * x) + more.q.dot(x), f_ref = 0.5 * ref.dot(more.P * ref) + more.q.dot(ref);
    EXPECT_NEAR(f, f_ref, 1e-9 * (1.0 + std::abs(f_ref)));
    EXPECT_LE((more.C * x - more.d).maxCoeff(), 1e-9);
    EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-3 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
    qp.clearUnfixedRows();
    ASSERT_TRUE(qp.solve(x).ok);
    EXPECT_LT((x - plain).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + plain.lpNorm<Eigen::Infinity>()));
    for (int k = 0; k < extra; ++k)
      qp.addRow(k, more.C.row(D.C.rows() + k).segment(qp.offset(k), qp.linkSize(k)).transpose(), 0, -1.0,
                more.d[D.d.rows() + k]);
  }
}

}  // namespace
}  // namespace pronk::planning
