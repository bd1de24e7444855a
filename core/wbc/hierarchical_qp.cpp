#include "core/wbc/hierarchical_qp.hpp"

#include <eiquadprog/eiquadprog-fast.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <algorithm>
#include <stdexcept>

namespace pronk::wbc {

using eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL;
using eiquadprog::solvers::EiquadprogFast;

namespace {

// X ← H X with H = I − τ [1; v][1; v]ᵀ, a column at a time: at these sizes (at most 30 rows) the
// dispatch of Eigen's general kernels costs more than the arithmetic.
template <typename X, typename V>
void reflectLeft(X&& x, const V& v, double tau) {
  if (tau == 0.0) return;
  const Eigen::Index len = v.size();
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    auto col = x.col(c);
    const double s = tau * (col[0] + v.dot(col.tail(len)));
    col[0] -= s;
    col.tail(len) -= s * v;
  }
}

// X ← X H, with w (X's rows) as the work vector.
template <typename X, typename V, typename W>
void reflectRight(X&& x, const V& v, double tau, W&& w) {
  if (tau == 0.0) return;
  const Eigen::Index len = v.size();
  w = x.col(0);
  for (Eigen::Index k = 0; k < len; ++k) w += v[k] * x.col(k + 1);
  w *= tau;
  x.col(0) -= w;
  for (Eigen::Index k = 0; k < len; ++k) x.col(k + 1) -= v[k] * w;
}

// R ← S Z, with Zt = Zᵀ over Z's first nz columns (so that a row of Z is a contiguous column of Zt)
// and t a work vector of nz. A task's row touches a few coordinates (a friction row one foot's
// force, a base row the base's six velocities), so each row of R sums the few rows of Z its
// nonzeros pick; a dense product does ten times the work on a friction row.
template <typename S, typename R>
void sparseRowsTimesZ(const S& s, const Eigen::MatrixXd& Zt, int nz, R&& r, double* t) {
  const double* zt = Zt.data();
  const Eigen::Index ld = Zt.outerStride();
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    std::fill(t, t + nz, 0.0);
    for (Eigen::Index k = 0; k < s.cols(); ++k) {
      const double a = s(i, k);
      if (a == 0.0) continue;
      const double* z = zt + k * ld;
      for (int c = 0; c < nz; ++c) t[c] += a * z[c];
    }
    for (int c = 0; c < nz; ++c) r(i, c) = t[c];
  }
}

}  // namespace

// One level's QPs in nz variables, for one value of nz (the null-space coordinates left): z with
// the level's own inequalities hard, and [z; v] with them softened by slacks v.
struct HierarchicalQp::SizedQp {
  Eigen::MatrixXd H, CI, CE;
  Eigen::VectorXd g, ci0, ce0, z;
  Eigen::VectorXd margin;  // f + v* − D x of the inequalities above
  Eigen::MatrixXd Hs, CIs;
  Eigen::VectorXd gs, zs;
  EiquadprogFast hard, soft;

  SizedQp(int nz, int rows, int in)
      : H(nz, nz),
        CI(rows, nz),
        CE(0, nz),
        g(nz),
        ci0(rows),
        ce0(0),
        z(nz),
        margin(rows),
        Hs(nz + in, nz + in),
        CIs(rows, nz + in),
        gs(nz + in),
        zs(nz + in) {
    hard.reset(static_cast<std::size_t>(nz), 0, static_cast<std::size_t>(rows));
    if (in > 0) soft.reset(static_cast<std::size_t>(nz + in), 0, static_cast<std::size_t>(rows));
  }
};

// The workspace of one level. Its QPs are solved in the null-space coordinates that remain, whose
// number depends on the ranks of the levels above; a QP of each possible size is made at
// construction (from n minus the equality rows above, up to n), so that no rank allocates.
struct HierarchicalQp::Work {
  int m_eq, m_in, rows;  // rows: the inequalities of the levels above and of this one
  int nz_min;
  Eigen::MatrixXd M;  // A Z
  Eigen::VectorXd r;  // b − A x
  Eigen::MatrixXd B;  // (A Z)ᵀ over the null-space columns, reduced in place by Householder QR
  Eigen::MatrixXd E;  // essential parts of the Householder vectors
  Eigen::VectorXd tau;
  Eigen::VectorXi perm;                      // the QR's column pivoting
  Eigen::VectorXd y, c;                      // least squares without inequalities, in the QR's coordinates
  Eigen::MatrixXd R, N;                      // a rank-deficient level's R₁ and R₁ R₁ᵀ
  std::vector<std::unique_ptr<SizedQp>> qp;  // by nz − nz_min; none when rows == 0

  Work(int n, int eq, int in, int prev_in, int prev_eq)
      : m_eq(eq),
        m_in(in),
        rows(prev_in + in),
        nz_min(std::max(0, n - prev_eq)),
        M(eq, n),
        r(eq),
        B(n, eq),
        E(n, eq),
        tau(eq),
        perm(eq),
        y(eq),
        c(eq),
        R(eq, eq),
        N(eq, eq) {
    if (rows == 0) return;
    for (int nz = nz_min; nz <= n; ++nz) qp.push_back(nz > 0 ? std::make_unique<SizedQp>(nz, rows, in) : nullptr);
  }
};

HierarchicalQp::HierarchicalQp(int n, const std::vector<LevelShape>& shapes)
    : n_(n),
      nz_(n),
      x_(Eigen::VectorXd::Zero(n)),
      Z_(Eigen::MatrixXd::Identity(n, n)),
      Z_next_(Eigen::MatrixXd::Zero(n, n)),
      Zt_(Eigen::MatrixXd::Zero(n, n)),
      Q_(Eigen::MatrixXd::Zero(n, n)),
      w_(Eigen::VectorXd::Zero(n)) {
  reflectors_.reserve(shapes.size());
  int prev_in = 0, prev_eq = 0, widest = n;
  for (const LevelShape& s : shapes) {
    prev_in += s.inequalities;
    widest = std::max(widest, s.equalities);
  }
  DZ_.setZero(prev_in, n);
  DZ_next_.setZero(prev_in, n);
  Dx_.setZero(prev_in);
  AH_.setZero(widest, n);
  work_.setZero(std::max(widest, prev_in));
  prev_in = 0;
  for (const LevelShape& s : shapes) {
    if (s.equalities < 0 || s.inequalities < 0) throw std::invalid_argument("HierarchicalQp: negative row count");
    levels_.push_back(Level{Eigen::MatrixXd::Zero(s.equalities, n), Eigen::VectorXd::Zero(s.equalities),
                            Eigen::MatrixXd::Zero(s.inequalities, n), Eigen::VectorXd::Zero(s.inequalities)});
    levels_work_.push_back(std::make_unique<Work>(n, s.equalities, s.inequalities, prev_in, prev_eq));
    slack_.push_back(Eigen::VectorXd::Zero(s.inequalities));
    status_.push_back(QpStatus::kOk);
    prev_in += s.inequalities;
    prev_eq += s.equalities;
  }
}

HierarchicalQp::~HierarchicalQp() = default;

// Z ← Z·Q[:, r:] with (A Z)ᵀ P = Q R a rank-revealing Householder QR (column pivoting P): the
// columns of Z stay orthonormal, packed to the left (nz_ of them).
//
// Until a level with inequalities needs Z itself, Z is kept as the reflectors of the levels that
// shrank it, Z = H₁ H₂ ⋯ [0; I]: the next level's A Z is then A with those reflectors applied,
// which is the QR of all the equalities so far continued level by level. Once formed (formZ), Z
// and D Z are updated by one product each with Q[:, r:], formed on its own from the level's
// reflectors. Applying every reflector to Z and D Z as rank-one updates, and forming Z from the
// identity, would cost about a fifth of a WBC tick.
//
// With `solve`, x first moves to the least-norm least-squares solution of A (x + Z z) = b, from
// the same factorization: with z = Q₁ y, the equalities read R₁ᵀ y = Pᵀ r, which is solved by
// substitution when R₁ is square (the level's rows are independent, the usual case) and by the
// rank × rank normal equations otherwise.
void HierarchicalQp::shrinkNullSpace(Work& w, bool solve) {
  const int nz = nz_, m = w.m_eq;
  auto B = w.B.topLeftCorner(nz, m);
  B = w.M.leftCols(nz).transpose();
  for (int c = 0; c < m; ++c) w.perm[c] = c;
  double scale = 1.0;
  for (int c = 0; c < m; ++c) scale = std::max(scale, B.col(c).norm());
  const double tol2 = rank_tolerance * scale * rank_tolerance * scale;
  int rank = 0;
  for (int j = 0; j < std::min(nz, m); ++j) {
    int best = j;
    double best_norm = -1.0;
    for (int c = j; c < m; ++c) {
      const double norm2 = B.col(c).tail(nz - j).squaredNorm();
      if (norm2 > best_norm) {
        best_norm = norm2;
        best = c;
      }
    }
    if (best_norm <= tol2) break;
    B.col(j).swap(B.col(best));
    std::swap(w.perm[j], w.perm[best]);
    double beta;
    auto essential = w.E.col(j).head(nz - j - 1);
    B.col(j).tail(nz - j).makeHouseholder(essential, w.tau[j], beta);
    B(j, j) = beta;  // B's upper triangle becomes R
    if (j + 1 < m) reflectLeft(B.block(j, j + 1, nz - j, m - j - 1), essential, w.tau[j]);
    rank = j + 1;
  }
  if (rank == 0) return;
  const Reflectors own{&w, rank, n_ - nz};
  // Z stays as reflectors unless it is formed already or D Z must follow it (a level with
  // inequalities above, solved while Z was the identity).
  const bool as_reflectors = !z_formed_ && dz_rows_ == 0;
  const bool z_is_identity = !z_formed_ && !as_reflectors;
  if (as_reflectors) reflectors_.push_back(own);  // capacity for every level: never allocates
  if (solve) {
    auto y = w.y.head(rank);
    if (rank == m) {
      for (int i = 0; i < m; ++i) y[i] = w.r[w.perm[i]];
      B.topLeftCorner(m, m).triangularView<Eigen::Upper>().transpose().solveInPlace(y);
    } else {
      auto R = w.R.topLeftCorner(rank, m);
      R = B.topRows(rank);
      for (int i = 1; i < rank; ++i) R.row(i).head(i).setZero();
      for (int i = 0; i < m; ++i) w.c[i] = w.r[w.perm[i]];
      Eigen::Ref<Eigen::MatrixXd> N = w.N.topLeftCorner(rank, rank);
      N.noalias() = R * R.transpose();
      y.noalias() = R * w.c.head(m);
      const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(N);  // in place: allocates nothing
      llt.solveInPlace(y);
    }
    // x += Z Q₁ y = Z Q [y; 0].
    if (as_reflectors) {
      w_.setZero();
      w_.segment(n_ - nz, rank) = y;
      for (auto it = reflectors_.rbegin(); it != reflectors_.rend(); ++it) applyOnTheLeft(*it, w_);
      x_ += w_;
    } else {
      auto v = w_.head(nz);
      v.head(rank) = y;
      v.tail(nz - rank).setZero();
      applyOnTheLeft(own, v);
      if (z_is_identity) {
        x_ += v;
      } else {
        x_.noalias() += Z_.leftCols(nz) * v;
      }
    }
  }
  const int left = nz - rank;
  nz_ = left;
  if (as_reflectors) return;
  auto Q = Q_.topLeftCorner(nz, left);
  Q.topRows(rank).setZero();
  Q.bottomRows(left).setIdentity();
  applyOnTheLeft(own, Q);
  if (z_is_identity) {
    Z_.leftCols(left) = Q;
    z_formed_ = true;
  } else {
    Z_next_.leftCols(left).noalias() = Z_.leftCols(nz) * Q;
    Z_.swap(Z_next_);
  }
  Zt_.topRows(left) = Z_.leftCols(left).transpose();
  if (dz_rows_ > 0) {
    DZ_next_.topLeftCorner(dz_rows_, left).noalias() = DZ_.topLeftCorner(dz_rows_, nz) * Q;
    DZ_.swap(DZ_next_);
  }
}

// X ← H X for the reflectors of one level, X's rows the coordinates they act on from the end
// (the last n − offset rows of an n-row X, or all the rows of a level's own Q).
template <typename Derived>
void HierarchicalQp::applyOnTheLeft(const Reflectors& h, Eigen::MatrixBase<Derived>& X) {
  const int len = n_ - h.offset;
  for (int j = h.rank - 1; j >= 0; --j) {
    reflectLeft(X.bottomRows(len - j), h.w->E.col(j).head(len - j - 1), h.w->tau[j]);
  }
}

// Z = H₁ H₂ ⋯ [0; I], nz_ columns.
void HierarchicalQp::formZ() {
  auto Z = Z_.leftCols(nz_);
  Z.topRows(n_ - nz_).setZero();
  Z.bottomRows(nz_).setIdentity();
  for (auto it = reflectors_.rbegin(); it != reflectors_.rend(); ++it) applyOnTheLeft(*it, Z);
  reflectors_.clear();
  z_formed_ = true;
  Zt_.topRows(nz_) = Z.transpose();
}

// The level's equalities in the null space left, M z ≈ r with M = A Z, r = b − A x. Before Z is
// formed, A Z is the last nz columns of A H₁ H₂ ⋯ (the identity's, while no level has removed a
// direction).
void HierarchicalQp::projectEqualities(Work& w, const Level& L) {
  const int nz = nz_;
  if (z_formed_) {
    sparseRowsTimesZ(L.A, Zt_, nz, w.M, w_.data());
  } else if (nz == n_) {
    w.M = L.A;
  } else {
    auto AH = AH_.topRows(w.m_eq);
    AH = L.A;
    for (const Reflectors& h : reflectors_) {
      const int len = n_ - h.offset;
      for (int j = 0; j < h.rank; ++j) {
        reflectRight(AH.rightCols(len - j), h.w->E.col(j).head(len - j - 1), h.w->tau[j], work_.head(w.m_eq));
      }
    }
    w.M.leftCols(nz) = AH.rightCols(nz);
  }
  w.r = L.b;
  w.r.noalias() -= L.A * x_;
}

bool HierarchicalQp::solveLevel(int k, bool last) {
  Work& w = *levels_work_[k];
  const Level& L = levels_[k];
  const int nz = nz_;
  if (w.m_eq > 0) projectEqualities(w, L);
  if (w.rows == 0) {
    // No inequality here or above: least squares.
    slack_[k].setZero();
    status_[k] = QpStatus::kOk;
    if (w.m_eq > 0) shrinkNullSpace(w, true);
    return true;
  }
  if (nz == 0) {
    // Nothing is free any more: this level's inequalities hold or not as they are.
    if (w.m_in > 0) slack_[k] = (L.D * x_ - L.f).cwiseMax(0.0);
    status_[k] = (w.m_in > 0 && slack_[k].maxCoeff() > 0.0) ? QpStatus::kSlackUsed : QpStatus::kOk;
    return true;
  }
  if (!z_formed_ && nz < n_) formZ();
  SizedQp& s = *w.qp[static_cast<std::size_t>(nz - w.nz_min)];
  if (w.m_eq > 0) {
    auto M = w.M.leftCols(nz);
    s.H.noalias() = M.transpose() * M;
    s.H.diagonal().array() += regularization;
    s.g.noalias() = -M.transpose() * w.r;
  } else {
    // Inequalities alone: the least change that meets them (a well-conditioned Hessian).
    s.H.setIdentity();
    s.g.setZero();
  }
  // Inequalities above (their slacks frozen), then this level's: −D Z z + (f + v* − D x) ≥ 0.
  // One above that x misses by a hair (roundoff, or the retry's margin below) may get no worse.
  // D Z of the levels above is kept up to date as Z shrinks; only this level's is multiplied.
  if (w.m_in > 0) {
    auto DZ = DZ_.middleRows(w.rows - w.m_in, w.m_in).leftCols(nz);
    if (nz == n_) {
      DZ = L.D;
    } else {
      sparseRowsTimesZ(L.D, Zt_, nz, DZ, w_.data());
    }
  }
  dz_rows_ = w.rows;
  s.CI = -DZ_.topLeftCorner(w.rows, nz);
  // D x of the levels above is kept up to date as x moves; only this level's is multiplied.
  if (w.m_in > 0) Dx_.segment(w.rows - w.m_in, w.m_in).noalias() = L.D * x_;
  int row = 0;
  for (int j = 0; j <= k; ++j) {
    const Level& P = levels_[j];
    const int m = P.D.rows();
    if (m == 0) continue;
    s.ci0.segment(row, m) = P.f - Dx_.segment(row, m);
    if (j < k) {
      s.margin.segment(row, m) = s.ci0.segment(row, m) + slack_[j];
      s.ci0.segment(row, m) = s.margin.segment(row, m).array().cwiseMax(0.0) + feasibility_tolerance;
    }
    row += m;
  }
  s.z.setZero();
  bool solved = s.hard.solve_quadprog(s.H, s.g, s.CE, s.ce0, s.CI, s.ci0, s.z) == EIQUADPROG_FAST_OPTIMAL;
  if (!solved && row > w.m_in) {
    // Many inherited constraints active at once (a degenerate vertex) can stall the dual active
    // set; loosening them by a hair (to that much past their bounds, never further) breaks the tie.
    s.ci0.head(row - w.m_in) =
        (s.margin.head(row - w.m_in).array() + 100 * feasibility_tolerance).cwiseMax(0.0) + feasibility_tolerance;
    s.z.setZero();
    solved = s.hard.solve_quadprog(s.H, s.g, s.CE, s.ce0, s.CI, s.ci0, s.z) == EIQUADPROG_FAST_OPTIMAL;
  }
  if (solved) {
    slack_[k].setZero();
    status_[k] = QpStatus::kOk;
  } else {
    // This level's inequalities cannot all hold: soften them, slack cost ½‖v‖².
    s.Hs.setZero();
    s.Hs.topLeftCorner(nz, nz) = s.H;
    s.Hs.bottomRightCorner(w.m_in, w.m_in).setIdentity();
    s.gs.setZero();
    s.gs.head(nz) = s.g;
    s.CIs.setZero();
    s.CIs.leftCols(nz) = s.CI;
    s.CIs.bottomRightCorner(w.m_in, w.m_in).setIdentity();
    s.zs.setZero();
    if (w.m_in > 0 && s.soft.solve_quadprog(s.Hs, s.gs, s.CE, s.ce0, s.CIs, s.ci0, s.zs) == EIQUADPROG_FAST_OPTIMAL) {
      s.z = s.zs.head(nz);
      slack_[k] = s.zs.tail(w.m_in);
      status_[k] = QpStatus::kSlackUsed;
    } else {
      // The QP failed (a degenerate vertex of the inherited constraints): this level changes
      // nothing, so every level above keeps what it achieved, and its own inequalities are
      // reported as slack.
      if (w.m_in > 0) slack_[k] = (L.D * x_ - L.f).cwiseMax(0.0);
      status_[k] = QpStatus::kFailed;
      ++failures_;
      if (w.m_eq > 0 && !last) shrinkNullSpace(w, false);
      return false;
    }
  }
  if (nz == n_) {
    x_ += s.z;
  } else {
    x_.noalias() += Z_.leftCols(nz) * s.z;
  }
  Dx_.head(w.rows).noalias() += DZ_.topLeftCorner(w.rows, nz) * s.z;
  // Shrink the null space by this level's equalities, for the levels below.
  if (w.m_eq > 0 && !last) shrinkNullSpace(w, false);
  return true;
}

QpStatus HierarchicalQp::solve(int count) {
  const int levels =
      count < 0 ? static_cast<int>(levels_.size()) : std::min<int>(count, static_cast<int>(levels_.size()));
  x_.setZero();
  nz_ = n_;  // Z is the identity, as no reflectors
  reflectors_.clear();
  z_formed_ = false;
  dz_rows_ = 0;
  bool slack = false, failed = false;
  for (int k = 0; k < levels; ++k) {
    failed = !solveLevel(k, k + 1 == levels) || failed;
    slack = slack || status_[k] == QpStatus::kSlackUsed;
  }
  return failed ? QpStatus::kFailed : (slack ? QpStatus::kSlackUsed : QpStatus::kOk);
}

}  // namespace pronk::wbc
