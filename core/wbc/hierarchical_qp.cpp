#include "core/wbc/hierarchical_qp.hpp"

#include <eiquadprog/eiquadprog-fast.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <algorithm>
#include <stdexcept>

namespace pronk::wbc {

using eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL;
using eiquadprog::solvers::EiquadprogFast;

// The workspace of one level, for both of its QPs: variables z (the null-space coordinates) with
// its own inequalities hard, and [z; v] with them softened by slacks v.
struct HierarchicalQp::Work {
  int m_eq, m_in;
  Eigen::MatrixXd M;  // A Z
  Eigen::VectorXd r;  // b − A x
  Eigen::MatrixXd B;  // (A Z)ᵀ over the null-space columns, reduced in place by Householder QR
  Eigen::MatrixXd E;  // essential parts of the Householder vectors
  Eigen::VectorXd tau, work;
  Eigen::MatrixXd H, CI, CE;
  Eigen::VectorXd g, ci0, ce0, z;
  Eigen::LLT<Eigen::MatrixXd> llt;  // for levels without any inequality: plain least squares
  Eigen::VectorXd step, Mz;
  Eigen::MatrixXd Hs, CIs;
  Eigen::VectorXd gs, ci0s, zs;
  EiquadprogFast hard, soft;

  Work(int n, int eq, int in, int prev)
      : m_eq(eq),
        m_in(in),
        M(eq, n),
        r(eq),
        B(n, eq),
        E(n, eq),
        tau(eq),
        work(n),
        H(n, n),
        CI(prev + in, n),
        CE(0, n),
        g(n),
        ci0(prev + in),
        ce0(0),
        z(n),
        llt(n),
        step(n),
        Mz(eq),
        Hs(n + in, n + in),
        CIs(prev + in, n + in),
        gs(n + in),
        ci0s(prev + in),
        zs(n + in) {
    hard.reset(static_cast<std::size_t>(n), 0, static_cast<std::size_t>(prev + in));
    soft.reset(static_cast<std::size_t>(n + in), 0, static_cast<std::size_t>(prev + in));
  }
};

HierarchicalQp::HierarchicalQp(int n, const std::vector<LevelShape>& shapes)
    : n_(n), nz_(n), x_(Eigen::VectorXd::Zero(n)), Z_(Eigen::MatrixXd::Identity(n, n)) {
  int prev = 0;
  for (const LevelShape& s : shapes) {
    if (s.equalities < 0 || s.inequalities < 0) throw std::invalid_argument("HierarchicalQp: negative row count");
    levels_.push_back(Level{Eigen::MatrixXd::Zero(s.equalities, n), Eigen::VectorXd::Zero(s.equalities),
                            Eigen::MatrixXd::Zero(s.inequalities, n), Eigen::VectorXd::Zero(s.inequalities)});
    work_.push_back(std::make_unique<Work>(n, s.equalities, s.inequalities, prev));
    slack_.push_back(Eigen::VectorXd::Zero(s.inequalities));
    status_.push_back(QpStatus::kOk);
    prev += s.inequalities;
  }
}

HierarchicalQp::~HierarchicalQp() = default;

// Z ← Z·Q[:, r:] with Q R = (A Z)ᵀ a rank-revealing Householder QR (column pivoting): the
// columns of Z stay orthonormal, packed to the left (nz_ of them), the rest exactly zero.
void HierarchicalQp::shrinkNullSpace(Work& w) {
  const int nz = nz_, m = w.m_eq;
  auto B = w.B.topLeftCorner(nz, m);
  B = w.M.leftCols(nz).transpose();
  double scale = 1.0;
  for (int c = 0; c < m; ++c) scale = std::max(scale, B.col(c).norm());
  const double tol = rank_tolerance * scale;
  int rank = 0;
  for (int j = 0; j < std::min(nz, m); ++j) {
    int best = j;
    double best_norm = -1.0;
    for (int c = j; c < m; ++c) {
      const double norm = B.col(c).tail(nz - j).norm();
      if (norm > best_norm) {
        best_norm = norm;
        best = c;
      }
    }
    if (best_norm <= tol) break;
    B.col(j).swap(B.col(best));
    double beta;
    auto essential = w.E.col(j).head(nz - j - 1);
    B.col(j).tail(nz - j).makeHouseholder(essential, w.tau[j], beta);
    if (j + 1 < m) B.block(j, j + 1, nz - j, m - j - 1).applyHouseholderOnTheLeft(essential, w.tau[j], w.work.data());
    Z_.block(0, j, n_, nz - j).applyHouseholderOnTheRight(essential, w.tau[j], w.work.data());
    rank = j + 1;
  }
  // Columns rank..nz−1 of Z·Q span the new null space: move them to the front.
  for (int c = 0; c < nz - rank; ++c) Z_.col(c) = Z_.col(c + rank);
  Z_.middleCols(nz - rank, rank).setZero();
  nz_ = nz - rank;
}

bool HierarchicalQp::solveLevel(int k) {
  Work& w = *work_[k];
  const Level& L = levels_[k];
  const int n = n_;
  // Least squares on this level's equalities, in the null space of those above. Only the first
  // nz columns of Z are live; products skip the zero ones.
  const int nz = nz_;
  if (w.m_eq > 0) {
    w.M.leftCols(nz).noalias() = L.A * Z_.leftCols(nz);
    w.M.rightCols(n - nz).setZero();
    w.r = L.b;
    w.r.noalias() -= L.A * x_;
    w.H.setZero();
    w.H.topLeftCorner(nz, nz).noalias() = w.M.leftCols(nz).transpose() * w.M.leftCols(nz);
    w.H.diagonal().array() += regularization;
    w.g.setZero();
    w.g.head(nz).noalias() = -w.M.leftCols(nz).transpose() * w.r;
  } else {
    // Inequalities alone: the least change that meets them (a well-conditioned Hessian).
    w.H.setIdentity();
    w.g.setZero();
  }
  // Coordinates outside the null space (zero columns of Z) move nothing: keep them well scaled.
  for (int j = nz; j < n; ++j) w.H(j, j) = 1.0;
  // Inequalities above (their slacks frozen), then this level's: −D Z z + (f + v* − D x) ≥ 0.
  int row = 0;
  for (int j = 0; j <= k; ++j) {
    const Level& P = levels_[j];
    const int m = P.D.rows();
    if (m == 0) continue;
    w.CI.block(row, 0, m, nz).noalias() = -P.D * Z_.leftCols(nz);
    w.CI.block(row, nz, m, n - nz).setZero();
    w.ci0.segment(row, m) = P.f;
    w.ci0.segment(row, m).noalias() -= P.D * x_;
    if (j < k) w.ci0.segment(row, m).array() += slack_[j].array() + feasibility_tolerance;
    row += m;
  }
  w.z.setZero();
  if (row == 0) {
    // No inequality anywhere above or here: least squares, refined so that the regularization
    // leaves no bias (each refinement shrinks it by ε/σ²).
    w.llt.compute(w.H);
    w.z = -w.g;
    w.llt.solveInPlace(w.z);
    for (int it = 0; it < 3 && w.m_eq > 0; ++it) {
      w.Mz.noalias() = w.M * w.z;
      w.step = -w.g;
      w.step.noalias() -= w.M.transpose() * w.Mz;
      w.llt.solveInPlace(w.step);
      w.z += w.step;
    }
    slack_[k].setZero();
    status_[k] = QpStatus::kOk;
    x_.noalias() += Z_.leftCols(nz) * w.z.head(nz);
    if (w.m_eq > 0) shrinkNullSpace(w);
    return true;
  }
  bool solved = w.hard.solve_quadprog(w.H, w.g, w.CE, w.ce0, w.CI, w.ci0, w.z) == EIQUADPROG_FAST_OPTIMAL;
  if (!solved && row > w.m_in) {
    // Many inherited constraints active at once (a degenerate vertex) can stall the dual active
    // set; loosening them by a hair breaks the tie.
    w.ci0.head(row - w.m_in).array() += 100 * feasibility_tolerance;
    w.z.setZero();
    solved = w.hard.solve_quadprog(w.H, w.g, w.CE, w.ce0, w.CI, w.ci0, w.z) == EIQUADPROG_FAST_OPTIMAL;
  }
  if (solved) {
    slack_[k].setZero();
    status_[k] = QpStatus::kOk;
  } else {
    // This level's inequalities cannot all hold: soften them, slack cost ½‖v‖².
    w.Hs.setZero();
    w.Hs.topLeftCorner(n, n) = w.H;
    w.Hs.bottomRightCorner(w.m_in, w.m_in).setIdentity();
    w.gs.setZero();
    w.gs.head(n) = w.g;
    w.CIs.setZero();
    w.CIs.leftCols(n) = w.CI;
    w.CIs.bottomRightCorner(w.m_in, w.m_in).setIdentity();
    w.ci0s = w.ci0;
    w.zs.setZero();
    if (w.m_in > 0 && w.soft.solve_quadprog(w.Hs, w.gs, w.CE, w.ce0, w.CIs, w.ci0s, w.zs) == EIQUADPROG_FAST_OPTIMAL) {
      w.z = w.zs.head(n);
      slack_[k] = w.zs.tail(w.m_in);
      status_[k] = QpStatus::kSlackUsed;
    } else {
      // The QP failed (a degenerate vertex of the inherited constraints): this level changes
      // nothing, so every level above keeps what it achieved, and its own inequalities are
      // reported as slack.
      w.z.setZero();
      if (w.m_in > 0) {
        slack_[k] = (L.D * x_ - L.f).cwiseMax(0.0);
      }
      status_[k] = QpStatus::kFailed;
      ++failures_;
      if (w.m_eq > 0) shrinkNullSpace(w);
      return false;
    }
  }
  x_.noalias() += Z_.leftCols(nz) * w.z.head(nz);
  // Shrink the null space by this level's equalities.
  if (w.m_eq > 0) shrinkNullSpace(w);
  return true;
}

QpStatus HierarchicalQp::solve(int count) {
  const int levels =
      count < 0 ? static_cast<int>(levels_.size()) : std::min<int>(count, static_cast<int>(levels_.size()));
  x_.setZero();
  Z_.setIdentity();
  nz_ = n_;
  bool slack = false, failed = false;
  for (int k = 0; k < levels; ++k) {
    failed = !solveLevel(k) || failed;
    slack = slack || status_[k] == QpStatus::kSlackUsed;
  }
  return failed ? QpStatus::kFailed : (slack ? QpStatus::kSlackUsed : QpStatus::kOk);
}

}  // namespace pronk::wbc
