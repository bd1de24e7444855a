#include "core/planning/chain_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace pronk::planning {

void ChainQp::reset(std::span<const int> block_sizes, int border) {
  n_.assign(block_sizes.begin(), block_sizes.end());
  off_.resize(n_.size());
  n_total_ = 0;
  for (std::size_t k = 0; k < n_.size(); ++k) {
    off_[k] = n_total_;
    n_total_ += n_[k];
  }
  nb_ = border;
  const int K = links();
  P_link_.resize(static_cast<std::size_t>(std::max(K, 0)));
  for (int k = 0; k < K; ++k) P_link_[k].setZero(linkSize(k), linkSize(k));
  q_.setZero(size());
  p_border_.setZero(nb_);
  link_rows_.assign(static_cast<std::size_t>(std::max(K, 0) + 1), RowSet{});
  for (int k = 0; k < K; ++k) link_rows_[k].a.resize(0, linkSize(k));
  row_at_.assign(link_rows_.size(), 0);
  D_.resize(n_.size());
  B_.resize(n_.size());
  llt_.resize(n_.size());
  for (std::size_t k = 0; k < n_.size(); ++k) {
    D_[k].setZero(n_[k], n_[k]);
    B_[k].setZero(n_[k], k + 1 < n_.size() ? n_[k + 1] : 0);
  }
  E_.setZero(n_total_, nb_);
  F_.setZero(n_total_, nb_);
  S_.setZero(nb_, nb_);
  z_last_.resize(0);  // a new problem: nothing to start from
}

void ChainQp::addLinkCost(int link, const Eigen::Ref<const Eigen::MatrixXd>& P,
                          const Eigen::Ref<const Eigen::VectorXd>& q) {
  P_link_[link] += P;
  q_.segment(off_[link], linkSize(link)) += q;
}

void ChainQp::addBorderCost(int i, double p, double q) {
  p_border_[i] += p;
  q_[n_total_ + i] += q;
}

void ChainQp::addRow(int link, const Eigen::Ref<const Eigen::VectorXd>& a, int border, double c, double d) {
  RowSet& set = link_rows_[link >= 0 ? link : links()];
  const int m = link >= 0 ? linkSize(link) : 0;
  if (set.count == set.a.rows()) set.a.conservativeResize(std::max<Eigen::Index>(8, 2 * set.a.rows()), m);
  // Each row scaled to unit norm: the same half-space, and Newton matrices the rows' units
  // (metres, ZMP edge products, slacks) do not skew.
  const double cb = border >= 0 ? c : 0.0;
  const double norm = std::sqrt((m > 0 ? a.squaredNorm() : 0.0) + cb * cb);
  const double scale = norm > 0.0 ? 1.0 / norm : 1.0;
  if (m > 0) set.a.row(set.count) = scale * a.transpose();
  set.border.resize(set.count + 1);
  set.c.resize(set.count + 1);
  set.d.resize(set.count + 1);
  set.border[set.count] = border;
  set.c[set.count] = scale * cb;
  set.d[set.count] = scale * d;
  ++set.count;
}

int ChainQp::rows() const {
  int n = 0;
  for (const RowSet& set : link_rows_) n += set.count;
  return n;
}

void ChainQp::markRowsFixed() {
  for (RowSet& set : link_rows_) set.fixed = set.count;
}

void ChainQp::clearUnfixedRows() {
  for (RowSet& set : link_rows_) set.count = set.fixed;
}

void ChainQp::indexRows() {
  int at = 0;
  for (std::size_t k = 0; k < link_rows_.size(); ++k) {
    row_at_[k] = at;
    at += link_rows_[k].count;
  }
}

void ChainQp::multiplyC(const Eigen::VectorXd& x, Eigen::VectorXd& out) const {
  for (std::size_t k = 0; k < link_rows_.size(); ++k) {
    const RowSet& set = link_rows_[k];
    auto o = out.segment(row_at_[k], set.count);
    if (set.a.cols() > 0)
      o.noalias() = set.a.topRows(set.count) * x.segment(off_[k], set.a.cols());
    else
      o.setZero();
    for (int i = 0; i < set.count; ++i)
      if (set.border[i] >= 0) o[i] += set.c[i] * x[n_total_ + set.border[i]];
  }
}

void ChainQp::multiplyP(const Eigen::VectorXd& x, Eigen::VectorXd& out) const {
  out.setZero(size());
  for (int k = 0; k < links(); ++k) {
    const int m = linkSize(k);
    out.segment(off_[k], m).noalias() += cost_scale_ * (P_link_[k] * x.segment(off_[k], m));
  }
  out.tail(nb_) = cost_scale_ * p_border_.cwiseProduct(x.tail(nb_));
}

void ChainQp::addCTranspose(const Eigen::VectorXd& z, Eigen::VectorXd& out) const {
  for (std::size_t k = 0; k < link_rows_.size(); ++k) {
    const RowSet& set = link_rows_[k];
    const auto zk = z.segment(row_at_[k], set.count);
    if (set.a.cols() > 0) out.segment(off_[k], set.a.cols()).noalias() += set.a.topRows(set.count).transpose() * zk;
    for (int i = 0; i < set.count; ++i)
      if (set.border[i] >= 0) out[n_total_ + set.border[i]] += zk[i] * set.c[i];
  }
}

bool ChainQp::factor(const Eigen::VectorXd& w) {
  const int nblocks = blocks();
  int rows_max = 0, m_max = 0;
  for (int k = 0; k < links(); ++k) {
    rows_max = std::max(rows_max, link_rows_[k].count);
    m_max = std::max(m_max, linkSize(k));
  }
  if (scaled_.rows() < rows_max || scaled_.cols() < m_max) scaled_.resize(rows_max, m_max);
  if (P_work_.rows() < m_max) P_work_.resize(m_max, m_max);
  E_.setZero();
  S_.setZero();
  S_.diagonal() = cost_scale_ * p_border_;
  for (int k = 0; k < nblocks; ++k) D_[k].setZero();
  for (std::size_t k = 0; k < link_rows_.size(); ++k) {
    const RowSet& set = link_rows_[k];
    const auto wk = w.segment(row_at_[k], set.count);
    if (set.a.cols() > 0) {
      // P_k + A_kᵀ W_k A_k, split over D_k, B_k and D_{k+1}.
      const int na = n_[k], nbk = n_[k + 1], m = na + nbk;
      auto K = P_work_.topLeftCorner(m, m);
      K = cost_scale_ * P_link_[k];
      if (set.count > 0) {
        auto A = scaled_.topLeftCorner(set.count, m);
        A.noalias() = wk.cwiseSqrt().asDiagonal() * set.a.topRows(set.count);
        K.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
        K.triangularView<Eigen::StrictlyUpper>() = K.transpose();
      }
      D_[k] += K.topLeftCorner(na, na);
      B_[k] = K.topRightCorner(na, nbk);
      D_[k + 1] += K.bottomRightCorner(nbk, nbk);
      for (int i = 0; i < set.count; ++i)
        if (set.border[i] >= 0)
          E_.col(set.border[i]).segment(off_[k], m) += (wk[i] * set.c[i]) * set.a.row(i).transpose();
    }
    for (int i = 0; i < set.count; ++i)
      if (set.border[i] >= 0) S_(set.border[i], set.border[i]) += wk[i] * set.c[i] * set.c[i];
  }
  // Block Cholesky along the chain: D_k ← D_k − U_{k−1}ᵀU_{k−1} = L_k L_kᵀ, B_k ← U_k = L_k⁻¹ B_k.
  for (int k = 0; k < nblocks; ++k) {
    // Empty blocks are skipped, not multiplied: Eigen's kernels touch element 0 of an empty one.
    if (n_[k] == 0) continue;
    if (k > 0 && n_[k - 1] > 0) D_[k].noalias() -= B_[k - 1].transpose() * B_[k - 1];
    llt_[k].compute(D_[k]);
    if (llt_[k].info() != Eigen::Success) return false;
    if (k + 1 < nblocks && n_[k + 1] > 0) llt_[k].matrixL().solveInPlace(B_[k]);
  }
  if (nb_ > 0) {
    F_ = E_;
    solveChain(F_);
    S_.noalias() -= E_.transpose() * F_;
    llt_border_.compute(S_);
    if (llt_border_.info() != Eigen::Success) return false;
  }
  return true;
}

void ChainQp::solveChain(Eigen::Ref<Eigen::MatrixXd> r) const {
  const int nblocks = blocks();
  for (int k = 0; k < nblocks; ++k) {
    if (n_[k] == 0) continue;
    auto rk = r.middleRows(off_[k], n_[k]);
    if (k > 0 && n_[k - 1] > 0) rk.noalias() -= B_[k - 1].transpose() * r.middleRows(off_[k - 1], n_[k - 1]);
    llt_[k].matrixL().solveInPlace(rk);
  }
  for (int k = nblocks - 1; k >= 0; --k) {
    if (n_[k] == 0) continue;
    auto rk = r.middleRows(off_[k], n_[k]);
    if (k + 1 < nblocks && n_[k + 1] > 0) rk.noalias() -= B_[k] * r.middleRows(off_[k + 1], n_[k + 1]);
    llt_[k].matrixU().solveInPlace(rk);
  }
}

void ChainQp::solveFactored(Eigen::VectorXd& r) const {
  solveChain(r.head(n_total_));
  if (nb_ == 0) return;
  // [K E; Eᵀ S₀] [xc; xb] = [rc; rb]: xc₀ = K⁻¹rc, (S₀ − EᵀF) xb = rb − Eᵀxc₀, xc = xc₀ − F xb.
  Eigen::VectorXd& rb = tmp_;
  rb = r.tail(nb_) - E_.transpose() * r.head(n_total_);
  llt_border_.solveInPlace(rb);
  r.head(n_total_).noalias() -= F_ * rb;
  r.tail(nb_) = rb;
}

void ChainQp::costMinimum(Eigen::VectorXd& x) {
  cost_scale_ = 1.0;
  indexRows();
  factor(Eigen::VectorXd::Zero(rows()));
  x = -q_;
  solveFactored(x);
}

ChainQp::Info ChainQp::solve(Eigen::VectorXd& x) { return solve(x, Options()); }

ChainQp::Info ChainQp::solve(Eigen::VectorXd& x, const Options& o) {
  Info info;
  const int m = rows();
  const int n = size();
  const bool warm = o.warm_start && m > 0 && z_last_.size() == m && x.size() == n;
  if (!warm) costMinimum(x);
  indexRows();
  if (m == 0) {
    info.ok = x.allFinite();
    return info;
  }
  // The cost scaled to gradients of order one, so that the multipliers are too and the start
  // below (z = 1) is not orders of magnitude from them.
  cost_scale_ = 1.0 / std::max(1.0, q_.lpNorm<Eigen::Infinity>());
  const Eigen::VectorXd q = cost_scale_ * q_;
  Eigen::VectorXd d(m), s(m), z(m), rp(m), rc(m), ds(m), dz(m), w(m), tmp(m);
  Eigen::VectorXd rd(n), dx(n), Px(n), Ctz(n);
  for (std::size_t k = 0; k < link_rows_.size(); ++k)
    for (int i = 0; i < link_rows_[k].count; ++i) d[row_at_[k] + i] = link_rows_[k].d[i];
  multiplyC(x, s);
  s = d - s;
  if (warm) {
    // Near the last solution, off the boundary by enough that a row changing sides takes a few
    // steps, not a stall (1e-3: 8.4 iterations on the flying trot's SQP; 1e-1: 11.6; cold 14.8).
    z = z_last_.cwiseMax(1e-3);
    s = s.cwiseMax(1e-3);
  } else {  // the cost's minimizer, every slack at least 1
    z.setOnes();
    s = s.cwiseMax(1.0);
  }
  const double scale_p = 1.0 + d.lpNorm<Eigen::Infinity>();
  // The Newton step for a complementarity target rc (s∘z − σμ, with the corrector's term):
  // (P + CᵀWC) dx = −r_d + Cᵀ((r_c − z∘r_p)/s), ds = −r_p − C dx, dz = −(r_c + z∘ds)/s.
  auto newton = [&] {
    dx = -rd;
    tmp = ((rc - z.cwiseProduct(rp)).array() / s.array()).matrix();
    addCTranspose(tmp, dx);
    solveFactored(dx);
    multiplyC(dx, ds);
    ds = -rp - ds;
    dz = ((-rc - z.cwiseProduct(ds)).array() / s.array()).matrix();
  };
  auto maxStep = [&] {
    double a = 1.0;
    for (int i = 0; i < m; ++i) {
      if (ds[i] < 0) a = std::min(a, -s[i] / ds[i]);
      if (dz[i] < 0) a = std::min(a, -z[i] / dz[i]);
    }
    return a;
  };
  for (int it = 0; it < o.max_iterations; ++it) {
    info.iterations = it;
    multiplyC(x, rp);
    rp += s - d;
    multiplyP(x, Px);
    Ctz.setZero();
    addCTranspose(z, Ctz);
    rd = Px + q + Ctz;
    const double mu = s.dot(z) / m;
    info.primal = rp.lpNorm<Eigen::Infinity>();
    info.dual = rd.lpNorm<Eigen::Infinity>();
    info.gap = mu;
    // The dual residual relative to the terms it sums (their round-off bounds it), the duality
    // gap sᵀz (the cost's distance from the dual's) relative to the cost.
    const double scale_d =
        1.0 + std::max({q.lpNorm<Eigen::Infinity>(), Px.lpNorm<Eigen::Infinity>(), Ctz.lpNorm<Eigen::Infinity>()});
    const double cost = 0.5 * x.dot(Px) + q.dot(x);
    if (info.primal <= o.tolerance * scale_p && info.dual <= o.dual_tolerance * scale_d &&
        mu * m <= o.tolerance * (1.0 + std::abs(cost))) {
      info.ok = true;
      z_last_ = z;
      return info;
    }
    w = (z.array() / s.array()).matrix();
    if (!factor(w)) return info;
    // Mehrotra: the affine step, the centring σ = (μ_aff/μ)³ it suggests, the corrected step.
    rc = s.cwiseProduct(z);
    newton();
    const double a_aff = maxStep();
    const double mu_aff = (s + a_aff * ds).dot(z + a_aff * dz) / m;
    const double sigma = std::pow(mu_aff / mu, 3);
    rc = s.cwiseProduct(z) + ds.cwiseProduct(dz);
    rc.array() -= sigma * mu;
    newton();
    const double a = std::min(1.0, 0.99 * maxStep());
    x += a * dx;
    s += a * ds;
    z += a * dz;
  }
  info.iterations = o.max_iterations;
  return info;
}

}  // namespace pronk::planning
