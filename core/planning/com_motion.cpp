#include "core/planning/com_motion.hpp"

#include <eiquadprog/eiquadprog-fast.hpp>
#include <nlopt.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/common/error.hpp"
#include "core/planning/chain_qp.hpp"
#include "core/planning/com_spline.hpp"
#include "core/planning/terrain.hpp"
#include "core/planning/turning.hpp"

namespace pronk::planning {
namespace {

constexpr int kSeg = 18;  // coefficients per segment: 3 axes × 6

ComState ballistic(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& g, double t) {
  return {p + v * t + 0.5 * g * t * t, v + g * t, g};
}

ComState segmentState(const ComPlanSegment& s, double t) {
  return {s.alpha * eta(t), s.alpha * etaDot(t), s.alpha * etaDdot(t)};
}

}  // namespace

double ComProblem::horizon() const {
  double t = 0.0;
  for (const ComSegmentSpec& s : segments) t += s.flight_before + s.duration;
  return t;
}

void setSegments(std::span<const ContactPhase> schedule, std::span<const std::array<Eigen::Vector2d, kLegs>> feet,
                 double max_segment, ComProblem& problem, double min_segment) {
  // The stance phases, each with the flight before it.
  std::vector<ComSegmentSpec> phases;
  double flight = 0.0;
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    const ContactPhase& ph = schedule[i];
    std::array<Eigen::Vector2d, kLegs> pts;
    int n = 0;
    for (int leg = 0; leg < kLegs; ++leg)
      if (ph.stance[leg]) pts[n++] = feet[i][leg];
    if (n == 0) {
      flight += ph.end - ph.start;
      continue;
    }
    ComSegmentSpec s;
    s.duration = ph.end - ph.start;
    s.flight_before = flight;
    s.polygon = supportPolygon(std::span<const Eigen::Vector2d>(pts.data(), n));
    phases.push_back(std::move(s));
    flight = 0.0;
  }
  problem.ends_in_flight = flight > 0.0;
  // A phase of a few ms (the horizon's cut, or a plan made just before a contact event) is no
  // segment of its own: a quintic over 1 ms is so ill-conditioned that the SQP diverged on it.
  // It joins its neighbour, with the neighbour's polygon: the next for the first, else the one
  // before. Not across a flight, whose ballistic conditions tie the segments on either side.
  for (std::size_t k = 0; k < phases.size() && phases.size() > 1;) {
    if (phases[k].duration >= min_segment) {
      ++k;
    } else if (k == 0 && phases[1].flight_before == 0.0) {
      phases[1].duration += phases[0].duration;
      phases[1].flight_before = phases[0].flight_before;
      phases.erase(phases.begin());
    } else if (k > 0 && phases[k].flight_before == 0.0) {
      phases[k - 1].duration += phases[k].duration;
      phases.erase(phases.begin() + static_cast<long>(k));
    } else {
      ++k;
    }
  }
  // Each phase in even pieces no longer than max_segment.
  problem.segments.clear();
  for (const ComSegmentSpec& ph : phases) {
    const int pieces = std::max(1, static_cast<int>(std::ceil(ph.duration / max_segment - 1e-9)));
    for (int k = 0; k < pieces; ++k) {
      ComSegmentSpec s = ph;
      s.duration = ph.duration / pieces;
      s.flight_before = k == 0 ? ph.flight_before : 0.0;
      s.same_support = k > 0;
      problem.segments.push_back(std::move(s));
    }
  }
}

ComState ComPlan::at(double t) const {
  if (segments.empty()) return ballistic(p0, v0, ends_in_flight ? g : Eigen::Vector3d::Zero(), t);
  if (t < segments.front().start) return ballistic(p0, v0, g, t);
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const ComPlanSegment& s = segments[k];
    const double end = s.start + s.duration;
    const bool last = k + 1 == segments.size();
    if (t <= end || (!last && t < segments[k + 1].start) || last) {
      if (t <= end) return segmentState(s, std::max(0.0, t - s.start));
      const ComState e = segmentState(s, s.duration);
      // A flight gap, or past the end: ballistic, or on at constant velocity.
      if (!last || ends_in_flight) return ballistic(e.p, e.v, g, t - end);
      return {e.p + e.v * (t - end), e.v, Eigen::Vector3d::Zero()};
    }
  }
  return segmentState(segments.back(), segments.back().duration);
}

ComSolverKind comSolverKind(const std::string& name) {
  if (name == "sqp") return ComSolverKind::kSqpChain;
  if (name == "sqp-dense") return ComSolverKind::kSqpEiquadprog;
  if (name == "slsqp") return ComSolverKind::kSlsqpNlopt;
  throw InputError("com solver", "unknown solver '" + name + "' (sqp | sqp-dense | slsqp)");
}

Eigen::Vector3d ComMotionOptimizer::regularizer(const ComProblem& pr, double t) {
  const double s = std::clamp(t, 0.0, pr.horizon());
  const Eigen::Vector2d d = arcDisplacement(pr.v_ref, pr.yaw_rate, s), xy = pr.path_start + d;
  return {xy.x(), xy.y(), pr.ground_height + pr.ground_gradient.dot(d) + pr.height};
}

// ---------------------------------------------------------------------------------------------
// The transcription, shared by both solvers. Internally each axis of segment k is written in
// normalized time s = t/Δt, x = η(s)ᵀ β (β_i = α_i Δt^(5−i)), so every coefficient is a length
// and the Hessian stays well conditioned for short and long segments alike.
struct ComMotionOptimizer::Impl {
  struct Sample {
    int seg = 0;
    double t = 0.0;       // from the plan's start
    Vector6d eta, etadd;  // η(s) and η̈(s)/Δt²
    int slack = 0;        // index of its slack variable
    double shrink = 0.0;  // the stability margin taken off every edge
    const SupportPolygon* polygon = nullptr;
    Eigen::Vector3d pi = Eigen::Vector3d::Zero();  // the path regularizer at t
  };
  using SegmentMatrix = Eigen::Matrix<double, kSeg, kSeg>;
  using SegmentVector = Eigen::Matrix<double, kSeg, 1>;

  // Sizes: nb coefficients, ns slacks (ε_z, ε_hard, one per soft sample), nv = nb + ns.
  int nb = 0, ns = 0, nv = 0;
  std::vector<Sample> samples;
  int zmp_rows = 0;
  const ComProblem* problem = nullptr;
  Eigen::Vector3d g, ground, normal;  // gravity; a point of the ground and its normal

  std::vector<SegmentMatrix> H_seg;  // the cost, ½ξᵀHξ + cᵀξ, by segment and slack
  std::vector<SegmentVector> c_seg;
  Eigen::VectorXd h_slack, c_slack;
  Eigen::MatrixXd H;  // nv × nv, assembled from them for the dense solvers
  Eigen::VectorXd c;
  Eigen::MatrixXd Aeq;  // neq × nb
  Eigen::VectorXd beq;
  Eigen::MatrixXd Glin;  // linear inequalities Glin ξ ≤ hlin
  Eigen::VectorXd hlin;

  // Equalities eliminated: β = βp + Zb yb; y = [yb; slacks].
  Eigen::MatrixXd Zb;
  Eigen::VectorXd bp;
  int nz = 0;  // yb size
  Eigen::MatrixXd Hr, Linv_t, CI, CI_lin, CE;
  Eigen::VectorXd cr, g0, ci0, ci0_lin, ce0, y, y_qp;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> PZ, AZ;  // per sample, rows x y z
  std::vector<Eigen::Vector3d> Pp, Ap;
  eiquadprog::solvers::EiquadprogFast qp;

  int slackZ() const { return nb; }
  int slackHard() const { return nb + 1; }

  // The transcription of a problem: its samples, then the cost, the equalities and the linear
  // inequalities (the ZMP rows are evaluated where they are used: forEachZmpRow).
  // The dense parts (H, the equalities, Glin) only for the solvers that eliminate the equalities.
  void build(const ComProblem& pr, const ComOptions& o, bool dense) {
    problem = &pr;
    g = {0, 0, -pr.gravity};
    // The ground at xy = 0: the ZMP rows' polygons are in world xy.
    ground = {0.0, 0.0, pr.ground_height - pr.ground_gradient.dot(pr.path_start)};
    normal = terrainNormal(pr.ground_gradient);
    buildSamples(pr, o);
    buildCost(pr);
    if (!dense) return;
    assembleDenseCost();
    buildEqualities(pr, o);
    buildLinearInequalities();
  }

  // Samples in time: N per segment, each with its polygon, stability margin and slack.
  void buildSamples(const ComProblem& pr, const ComOptions& o) {
    const int n_seg = static_cast<int>(pr.segments.size());
    nb = kSeg * n_seg;
    const int N = std::max(2, o.samples_per_segment);
    samples.clear();
    zmp_rows = 0;
    int soft = 0;
    double t0 = 0.0;
    for (int k = 0; k < n_seg; ++k) {
      const ComSegmentSpec& sp = pr.segments[k];
      t0 += sp.flight_before;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& v : sp.polygon.vertices) centre += v;
      if (!sp.polygon.vertices.empty()) centre /= static_cast<double>(sp.polygon.vertices.size());
      const double shrink = std::clamp(sp.polygon.margin(centre) / 3.0, 0.0, pr.zmp_margin);
      for (int j = 0; j < N; ++j) {
        const double s = static_cast<double>(j) / (N - 1);
        Sample smp;
        smp.seg = k;
        smp.t = t0 + s * sp.duration;
        smp.eta = eta(s);
        smp.etadd = etaDdot(s) / (sp.duration * sp.duration);
        smp.polygon = &sp.polygon;
        smp.pi = regularizer(pr, smp.t);
        smp.shrink = shrink;
        smp.slack = soft < o.soft_samples ? 2 + soft++ : 1;
        samples.push_back(smp);
        zmp_rows += static_cast<int>(sp.polygon.edges.size());
      }
      t0 += sp.duration;
    }
    ns = 2 + soft;
    for (Sample& s : samples) s.slack += nb;  // slack indices in ξ
    nv = nb + ns;
  }

  // ½ξᵀHξ + cᵀξ: acceleration, the path regularizer at the samples, the slacks' penalties. The
  // cost is block diagonal: one 18 × 18 block per segment (H_seg, c_seg) and a diagonal on the
  // slacks (h_slack, c_slack); the dense H is assembled from them where a solver needs it.
  void buildCost(const ComProblem& pr) {
    const int n_seg = static_cast<int>(pr.segments.size());
    const ComWeights& w = pr.weights;
    H_seg.assign(static_cast<std::size_t>(n_seg), SegmentMatrix::Zero());
    c_seg.assign(static_cast<std::size_t>(n_seg), SegmentVector::Zero());
    const Matrix6d Q1 = accelerationCost(1.0);
    for (int k = 0; k < n_seg; ++k) {
      const double dt = pr.segments[k].duration;
      for (int ax = 0; ax < 3; ++ax) H_seg[k].block<6, 6>(6 * ax, 6 * ax) += 2 * w.acceleration * Q1 / (dt * dt * dt);
    }
    for (const Sample& s : samples) {
      for (int ax = 0; ax < 3; ++ax) {
        const double wa = ax < 2 ? w.path_xy : w.path_z;
        H_seg[s.seg].block<6, 6>(6 * ax, 6 * ax) += 2 * wa * s.eta * s.eta.transpose();
        c_seg[s.seg].segment<6>(6 * ax) -= 2 * wa * s.pi[ax] * s.eta;
      }
    }
    h_slack.setZero(ns);
    c_slack.setZero(ns);
    h_slack[0] = 2 * w.overshoot_quad;  // ε_z
    c_slack[0] = w.overshoot_lin;
    // The shared slack of the hard ZMP rows: an exact penalty, so that a request beyond reach
    // still has a plan (the nearest one) instead of an infeasible QP.
    h_slack[1] = 2 * w.soft_quad;
    c_slack[1] = 100 * w.soft_lin;
    for (int i = 2; i < ns; ++i) {
      h_slack[i] = 2 * w.soft_quad;
      c_slack[i] = w.soft_lin;
    }
    for (SegmentMatrix& Hk : H_seg) Hk.diagonal().array() += 1e-9;
    h_slack.array() += 1e-9;
  }

  void assembleDenseCost() {
    H.setZero(nv, nv);
    c.setZero(nv);
    for (std::size_t k = 0; k < H_seg.size(); ++k) {
      H.block<kSeg, kSeg>(kSeg * static_cast<int>(k), kSeg * static_cast<int>(k)) = H_seg[k];
      c.segment<kSeg>(kSeg * static_cast<int>(k)) = c_seg[k];
    }
    H.diagonal().tail(ns) = h_slack;
    c.tail(ns) = c_slack;
  }

  // Equalities on β: the initial state, continuity at every junction, ballistic flights.
  void buildEqualities(const ComProblem& pr, const ComOptions& o) {
    const int n_seg = static_cast<int>(pr.segments.size());
    std::vector<std::pair<Eigen::VectorXd, double>> rows;
    auto row = [&](int seg, double s, int deriv, int ax) {
      Eigen::VectorXd r = Eigen::VectorXd::Zero(nb);
      const double dt = pr.segments[seg].duration;
      const Vector6d b = deriv == 0 ? eta(s) : deriv == 1 ? Vector6d(etaDot(s) / dt) : Vector6d(etaDdot(s) / (dt * dt));
      r.segment<6>(kSeg * seg + 6 * ax) = b;
      return r;
    };
    for (int ax = 0; ax < 3; ++ax) {
      const ComSegmentSpec& first = pr.segments.front();
      if (first.flight_before > 0) {
        const ComState land = ballistic(pr.p0, pr.v0, g, first.flight_before);
        rows.emplace_back(row(0, 0, 0, ax), land.p[ax]);
        rows.emplace_back(row(0, 0, 1, ax), land.v[ax]);
        rows.emplace_back(row(0, 0, 2, ax), g[ax]);
      } else {
        rows.emplace_back(row(0, 0, 0, ax), pr.p0[ax]);
        rows.emplace_back(row(0, 0, 1, ax), pr.v0[ax]);
        if (pr.use_initial_acceleration) rows.emplace_back(row(0, 0, 2, ax), pr.a0[ax]);
      }
      for (int k = 0; k + 1 < n_seg; ++k) {
        const double tf = pr.segments[k + 1].flight_before;
        if (tf <= 0) {
          const bool acc =
              o.acceleration_continuity == AccelerationContinuity::kEverywhere ||
              (o.acceleration_continuity == AccelerationContinuity::kWithinSupport && pr.segments[k + 1].same_support);
          for (int d = 0; d < (acc ? 3 : 2); ++d) rows.emplace_back(row(k, 1, d, ax) - row(k + 1, 0, d, ax), 0.0);
        } else {  // ballistic flight between lift-off (end of k) and touch-down (start of k+1)
          rows.emplace_back(row(k, 1, 2, ax), g[ax]);
          rows.emplace_back(row(k + 1, 0, 2, ax), g[ax]);
          rows.emplace_back(row(k + 1, 0, 1, ax) - row(k, 1, 1, ax), g[ax] * tf);
          rows.emplace_back(row(k + 1, 0, 0, ax) - row(k, 1, 0, ax) - tf * row(k, 1, 1, ax), 0.5 * g[ax] * tf * tf);
        }
      }
      if (pr.ends_in_flight) rows.emplace_back(row(n_seg - 1, 1, 2, ax), g[ax]);
    }
    Aeq.resize(static_cast<Eigen::Index>(rows.size()), nb);
    beq.resize(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      Aeq.row(static_cast<Eigen::Index>(i)) = rows[i].first.transpose();
      beq[static_cast<Eigen::Index>(i)] = rows[i].second;
    }
  }

  // Linear inequalities: |p_z(t_j) − π_z(t_j)| ≤ ε_z at every sample, and slacks ≥ 0.
  void buildLinearInequalities() {
    const int n_lin = 2 * static_cast<int>(samples.size()) + ns;
    Glin.setZero(n_lin, nv);
    hlin.setZero(n_lin);
    int r = 0;
    for (const Sample& s : samples) {
      for (double sign : {1.0, -1.0}) {
        Glin.block<1, 6>(r, kSeg * s.seg + 2 * 6) = sign * s.eta.transpose();  // the z polynomial
        Glin(r, slackZ()) = -1.0;
        hlin[r++] = sign * s.pi.z();
      }
    }
    for (int i = 0; i < ns; ++i) {
      Glin(r, nb + i) = -1.0;
      hlin[r++] = 0.0;
    }
  }

  // The null space of the equalities, the reduced Hessian and its factor, and the per-sample
  // maps y → p, p̈. False if the equalities are inconsistent.
  bool eliminate() {
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Aeq);
    bp = cod.solve(beq);
    if ((Aeq * bp - beq).lpNorm<Eigen::Infinity>() > 1e-8 * (1.0 + beq.lpNorm<Eigen::Infinity>())) return false;
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Aeq.transpose());
    const int rank = static_cast<int>(qr.rank());
    nz = nb - rank;
    const Eigen::MatrixXd Q = qr.householderQ();
    Zb = Q.rightCols(nz);
    const int n = nz + ns;
    Hr.setZero(n, n);
    Hr.topLeftCorner(nz, nz) = Zb.transpose() * H.topLeftCorner(nb, nb) * Zb;
    Hr.bottomRightCorner(ns, ns) = H.bottomRightCorner(ns, ns);
    cr.setZero(n);
    cr.head(nz) = Zb.transpose() * (H.topLeftCorner(nb, nb) * bp + c.head(nb));
    cr.tail(ns) = c.tail(ns);
    const Eigen::LLT<Eigen::MatrixXd> llt(Hr);
    if (llt.info() != Eigen::Success) return false;
    // L⁻ᵀ, handed to the QP solver each iteration instead of factoring Hr again.
    Linv_t = Eigen::MatrixXd::Identity(n, n);
    llt.matrixU().solveInPlace(Linv_t);
    // CI y + ci0 ≥ 0  ⇔  G ξ ≤ h with ξ = ξp + blockdiag(Zb, I) y.
    const int n_lin = static_cast<int>(Glin.rows());
    CI_lin.resize(n_lin, n);
    CI_lin.leftCols(nz) = -Glin.leftCols(nb) * Zb;
    CI_lin.rightCols(ns) = -Glin.rightCols(ns);
    ci0_lin = hlin - Glin.leftCols(nb) * bp;
    PZ.resize(samples.size());
    AZ.resize(samples.size());
    Pp.resize(samples.size());
    Ap.resize(samples.size());
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const Sample& s = samples[j];
      PZ[j].resize(3, nz);
      AZ[j].resize(3, nz);
      for (int ax = 0; ax < 3; ++ax) {
        const int i = kSeg * s.seg + 6 * ax;
        PZ[j].row(ax) = s.eta.transpose() * Zb.middleRows(i, 6);
        AZ[j].row(ax) = s.etadd.transpose() * Zb.middleRows(i, 6);
        Pp[j][ax] = s.eta.dot(bp.segment<6>(i));
        Ap[j][ax] = s.etadd.dot(bp.segment<6>(i));
      }
    }
    return true;
  }

  Eigen::VectorXd xiOf(const Eigen::VectorXd& yv) const {
    Eigen::VectorXd xi(nv);
    xi.head(nb) = bp + Zb * yv.head(nz);
    xi.tail(ns) = yv.tail(ns);
    return xi;
  }

  // CoM position and acceleration at a sample, from ξ.
  void stateAt(const Sample& s, const Eigen::VectorXd& xi, Eigen::Vector3d& p, Eigen::Vector3d& a) const {
    for (int ax = 0; ax < 3; ++ax) {
      const int i = kSeg * s.seg + 6 * ax;
      p[ax] = s.eta.dot(xi.segment<6>(i));
      a[ax] = s.etadd.dot(xi.segment<6>(i));
    }
  }

  static Eigen::Vector3d edge3(const PolygonEdge& e) { return {e.d.x(), e.d.y(), 0.0}; }

  // One ZMP row at ξ: c_e(p(t_j), p̈(t_j)) − slack_j ≤ 0 for an edge e of sample j's polygon.
  struct ZmpRow {
    std::size_t sample = 0;
    const Sample* s = nullptr;
    double row = 0.0;                                                                    // c_e − slack_j
    double value = 0.0;                                                                  // c_e
    Eigen::Vector3d grad_p = Eigen::Vector3d::Zero(), grad_a = Eigen::Vector3d::Zero();  // ∂c_e/∂p, ∂c_e/∂p̈
  };

  // Every ZMP row, evaluated at ξ, in order (sample by sample, edge by edge).
  template <typename F>
  void forEachZmpRow(const Eigen::VectorXd& xi, F&& f) const {
    ZmpRow r;
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const Sample& s = samples[j];
      Eigen::Vector3d p, a;
      stateAt(s, xi, p, a);
      r.sample = j;
      r.s = &s;
      for (const PolygonEdge& e : s.polygon->edges) {
        r.value = zmpConstraint(p - ground, a, edge3(e), e.r - s.shrink, normal, g);
        zmpConstraintGradient(p - ground, a, edge3(e), e.r - s.shrink, normal, g, r.grad_p, r.grad_a);
        r.row = r.value - xi[s.slack];
        f(static_cast<const ZmpRow&>(r));
      }
    }
  }

  double objective(const Eigen::VectorXd& xi) const {
    double f = 0.0;
    for (std::size_t k = 0; k < H_seg.size(); ++k) {
      const auto b = xi.segment<kSeg>(kSeg * static_cast<int>(k));
      f += 0.5 * b.dot(H_seg[k] * b) + c_seg[k].dot(b);
    }
    const auto sl = xi.tail(ns);
    return f + 0.5 * sl.dot(h_slack.cwiseProduct(sl)) + c_slack.dot(sl);
  }

  // Every ZMP row linearized at (p_lin, p̈_lin), in forEachZmpRow's order: f(sample j, its
  // sample, the edge's offset r, c₀, ∇_p c, ∇_p̈ c) — the QPs' rows, c₀ + ∇_p cᵀ(p − p_lin) +
  // ∇_p̈ cᵀ(p̈ − p̈_lin) − slack ≤ 0.
  template <typename F>
  void forEachLinearizedRow(const std::vector<Eigen::Vector3d>& p_lin, const std::vector<Eigen::Vector3d>& a_lin,
                            F&& f) const {
    Eigen::Vector3d gp, ga;
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const Sample& s = samples[j];
      for (const PolygonEdge& e : s.polygon->edges) {
        const double r = e.r - s.shrink;
        const double c0 = zmpConstraint(p_lin[j] - ground, a_lin[j], edge3(e), r, normal, g);
        zmpConstraintGradient(p_lin[j] - ground, a_lin[j], edge3(e), r, normal, g, gp, ga);
        f(j, s, e, r, c0, gp, ga);
      }
    }
  }

  // The largest gap between the ZMP rows at ξ and their linearization at (p_lin, a_lin): how
  // far the QP's model was from the constraint at its solution.
  double linearizationError(const Eigen::VectorXd& xi, const std::vector<Eigen::Vector3d>& p_lin,
                            const std::vector<Eigen::Vector3d>& a_lin) const {
    double err = 0.0;
    Eigen::Vector3d p, a;
    forEachLinearizedRow(p_lin, a_lin, [&](std::size_t j, const Sample& s, const PolygonEdge& e, double r, double c0,
                                           const Eigen::Vector3d& gp, const Eigen::Vector3d& ga) {
      stateAt(s, xi, p, a);
      const double c_at = zmpConstraint(p - ground, a, edge3(e), r, normal, g);
      err = std::max(err, std::abs(c_at - (c0 + gp.dot(p - p_lin[j]) + ga.dot(a - a_lin[j]))));
    });
    return err;
  }

  double hardViolation(const Eigen::VectorXd& xi) const {
    double v = -std::numeric_limits<double>::infinity();
    forEachZmpRow(xi, [&](const ZmpRow& r) {
      if (r.s->slack == slackHard()) v = std::max(v, r.value);
    });
    return samples.empty() ? 0.0 : v;
  }

  // ℓ1 merit: cost plus a large weight on the ZMP rows' violation beyond their slacks.
  double merit(const Eigen::VectorXd& xi) const {
    double viol = 0.0;
    forEachZmpRow(xi, [&](const ZmpRow& r) { viol += std::max(0.0, r.row); });
    return objective(xi) + 1e6 * viol;
  }

  Eigen::VectorXd equalityMinimum() const {
    Eigen::VectorXd yv = -Linv_t * (Linv_t.transpose() * cr);
    yv.tail(ns).setZero();
    return yv;
  }

  // --- SQP on eiquadprog -------------------------------------------------------------------
  // With the factor provided, some builds of EiquadprogFast start from +H⁻¹g₀ instead of the
  // unconstrained minimizer −H⁻¹g₀ (a missing negation under OPTIMIZE_UNCONSTR_MINIM); g₀ is
  // used nowhere else. Probe once with min ½x² + x (x* = −1) and pass the gradient accordingly.
  static double inverseGradientSign() {
    static const double sign = [] {
      eiquadprog::solvers::EiquadprogFast probe;
      probe.reset(1, 0, 0);
      probe.m_J = Eigen::MatrixXd::Identity(1, 1);
      probe.is_inverse_provided_ = true;
      Eigen::MatrixXd H1 = Eigen::MatrixXd::Identity(1, 1), CE0(0, 1), CI0(0, 1);
      Eigen::VectorXd g1 = Eigen::VectorXd::Ones(1), e0(0), x(1);
      probe.solve_quadprog(H1, g1, CE0, e0, CI0, e0, x);
      return x[0] < 0 ? 1.0 : -1.0;
    }();
    return sign;
  }

  // Linearize the ZMP rows at (p_j, p̈_j) and solve the convex QP for y.
  bool solveQp(const std::vector<Eigen::Vector3d>& p_lin, const std::vector<Eigen::Vector3d>& a_lin) {
    const int n = nz + ns;
    const int n_lin = static_cast<int>(Glin.rows());
    const int m = n_lin + zmp_rows;
    // The linear rows were mapped to y once (eliminate()); only the ZMP rows change.
    if (CI.rows() != m || CI.cols() != n) CI.resize(m, n);
    ci0.resize(m);
    CI.topRows(n_lin) = CI_lin;
    ci0.head(n_lin) = ci0_lin;
    CI.bottomRows(zmp_rows).setZero();
    int r = n_lin;
    forEachLinearizedRow(p_lin, a_lin, [&](std::size_t j, const Sample& s, const PolygonEdge&, double, double c0,
                                           const Eigen::Vector3d& gp, const Eigen::Vector3d& ga) {
      // p = Pp + PZ y, p̈ = Ap + AZ y; eiquadprog's rows are CI y + ci0 ≥ 0.
      CI.row(r).head(nz) = -(gp.transpose() * PZ[j] + ga.transpose() * AZ[j]);
      CI(r, s.slack - nb + nz) = 1.0;
      ci0[r] = -(c0 + gp.dot(Pp[j] - p_lin[j]) + ga.dot(Ap[j] - a_lin[j]));
      ++r;
    });
    CE.resize(0, n);
    ce0.resize(0);
    qp.reset(static_cast<std::size_t>(n), 0, static_cast<std::size_t>(m));
    qp.m_J = Linv_t;  // the solver updates it in place
    qp.is_inverse_provided_ = true;
    y_qp.setZero(n);
    g0 = inverseGradientSign() * cr;
    return qp.solve_quadprog(Hr, g0, CE, ce0, CI, ci0, y_qp) == eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL;
  }

  // The SQP, for either transcription: linearize the ZMP rows at the iterate (the warm plan
  // first), solve the convex QP (solveQp(p_lin, a_lin, ξ_qp) → false if it failed), step towards
  // its solution on the ℓ1 merit. Every step is in ξ, to which both transcriptions map linearly.
  template <typename SolveQp>
  ComSolveInfo sqp(const ComOptions& o, const ComPlan* warm, double shift, Eigen::VectorXd xi, SolveQp&& solveQp) {
    ComSolveInfo info;
    std::vector<Eigen::Vector3d> p_lin(samples.size()), a_lin(samples.size());
    auto linearizeAt = [&](const Eigen::VectorXd& x) {
      for (std::size_t j = 0; j < samples.size(); ++j) stateAt(samples[j], x, p_lin[j], a_lin[j]);
    };
    if (warm != nullptr && !warm->segments.empty()) {
      for (std::size_t j = 0; j < samples.size(); ++j) {
        const ComState s = warm->at(samples[j].t + shift);
        p_lin[j] = s.p;
        a_lin[j] = s.a;
      }
    } else {
      linearizeAt(xi);
    }
    bool have_iterate = warm == nullptr;
    Eigen::VectorXd xi_new(nv);
    for (int it = 0; it < o.max_iterations; ++it) {
      info.iterations = it + 1;
      if (!solveQp(p_lin, a_lin, xi_new)) return info;
      const double lin_err = linearizationError(xi_new, p_lin, a_lin);
      double step = 1.0;
      if (have_iterate) {
        // Backtrack on the ℓ1 merit when the bilinear terms made the full step worse.
        const double m0 = merit(xi);
        while (step > 1.0 / 16 && merit(xi + step * (xi_new - xi)) > m0 + 1e-12 * std::abs(m0)) step *= 0.5;
      }
      const double dxi = have_iterate ? (xi_new - xi).lpNorm<Eigen::Infinity>() * step : 1.0;
      if (have_iterate)
        xi += step * (xi_new - xi);
      else
        xi = xi_new;
      have_iterate = true;
      linearizeAt(xi);
      if ((lin_err < o.zmp_tolerance * problem->gravity && step == 1.0) || dxi < o.tolerance) break;
    }
    // Out of iterations the last iterate is still the best there is; the planner judges it by
    // its ZMP violation and overshoot (planner.hpp), not by how the iterations ended.
    info.ok = true;
    return finish(info, xi);
  }

  ComSolveInfo solveSqp(const ComOptions& o, const ComPlan* warm, double shift) {
    return sqp(o, warm, shift, xiOf(equalityMinimum()),
               [&](const std::vector<Eigen::Vector3d>& p_lin, const std::vector<Eigen::Vector3d>& a_lin,
                   Eigen::VectorXd& xi_qp) {
                 if (!solveQp(p_lin, a_lin)) return false;
                 xi_qp = xiOf(y_qp);
                 return true;
               });
  }

  // --- SQP in knot states (the default) ----------------------------------------------------
  // The variables are the CoM's state (p, v, p̈ per axis) at every junction of segments, a knot,
  // instead of the segments' coefficients: a segment is the quintic Hermite interpolant of its
  // two knots. The equalities vanish — continuity is two segments sharing a knot, a flight maps
  // the lift-off state to the touch-down state, the initial state fixes the first knot — and
  // every cost term and ZMP row couples only a segment's two knots, so each QP is a chain
  // (chain_qp.hpp) solved in time linear in the segments. Same problem, same solution.
  struct KnotSide {  // the state (p, v, p̈) of axis ax at one side of a knot: S x_ax + s0.col(ax)
    Eigen::Matrix<double, 3, 4> S = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Matrix3d s0 = Eigen::Matrix3d::Zero();
  };
  struct Knot {
    int m = 0;             // variables per axis; the knot's x is [x_x; x_y; x_z]
    KnotSide left, right;  // the end of the segment before, the start of the one after
  };
  std::vector<Knot> knots;
  std::vector<Eigen::MatrixXd> T;  // per segment: β_k = T_k [x_k; x_{k+1}] + t_k
  std::vector<SegmentVector> t_seg;
  ChainQp chain;
  Eigen::VectorXd x_chain;
  bool chain_warm = false;

  // β of one axis from its Hermite data [x(0), x'(0), x''(0), x(1), x'(1), x''(1)] in s = t/Δt.
  static const Matrix6d& hermite() {
    static const Matrix6d inv = [] {
      Matrix6d E;
      E << eta(0).transpose(), etaDot(0).transpose(), etaDdot(0).transpose(), eta(1).transpose(),
          etaDot(1).transpose(), etaDdot(1).transpose();
      return Matrix6d(E.inverse());
    }();
    return inv;
  }

  // The knots of the problem: what each side's state is in its variables (the same junctions,
  // flights and continuity as buildEqualities).
  void buildKnots(const ComProblem& pr, const ComOptions& o) {
    const int n_seg = static_cast<int>(pr.segments.size());
    knots.assign(static_cast<std::size_t>(n_seg + 1), Knot{});
    auto free = [](KnotSide& side, int slot_p, int slot_v, int slot_a) {
      side.S(0, slot_p) = side.S(1, slot_v) = 1.0;
      if (slot_a >= 0) side.S(2, slot_a) = 1.0;
    };
    Knot& start = knots.front();
    if (pr.segments.front().flight_before > 0) {  // the landing of a flight under way: fixed
      const ComState land = ballistic(pr.p0, pr.v0, g, pr.segments.front().flight_before);
      for (int ax = 0; ax < 3; ++ax) start.right.s0.col(ax) << land.p[ax], land.v[ax], g[ax];
    } else {
      for (int ax = 0; ax < 3; ++ax)
        start.right.s0.col(ax) << pr.p0[ax], pr.v0[ax], pr.use_initial_acceleration ? pr.a0[ax] : 0.0;
      if (!pr.use_initial_acceleration) {
        start.m = 1;
        start.right.S(2, 0) = 1.0;
      }
    }
    for (int j = 1; j < n_seg; ++j) {
      Knot& kn = knots[j];
      const double tf = pr.segments[j].flight_before;
      if (tf > 0) {  // lift-off state (p, v) with p̈ = g; the touch-down is ballistic from it
        kn.m = 2;
        free(kn.left, 0, 1, -1);
        kn.right.S(0, 0) = kn.right.S(1, 1) = 1.0;
        kn.right.S(0, 1) = tf;
        for (int ax = 0; ax < 3; ++ax) {
          kn.left.s0(2, ax) = g[ax];
          kn.right.s0.col(ax) << 0.5 * g[ax] * tf * tf, g[ax] * tf, g[ax];
        }
        continue;
      }
      const bool acc = o.acceleration_continuity == AccelerationContinuity::kEverywhere ||
                       (o.acceleration_continuity == AccelerationContinuity::kWithinSupport &&
                        pr.segments[j].same_support);
      kn.m = acc ? 3 : 4;  // p, v and one p̈, or a p̈ on either side
      free(kn.left, 0, 1, 2);
      free(kn.right, 0, 1, acc ? 2 : 3);
    }
    Knot& end = knots.back();
    end.m = pr.ends_in_flight ? 2 : 3;
    free(end.left, 0, 1, pr.ends_in_flight ? -1 : 2);
    if (pr.ends_in_flight)
      for (int ax = 0; ax < 3; ++ax) end.left.s0(2, ax) = g[ax];

    T.resize(static_cast<std::size_t>(n_seg));
    t_seg.assign(static_cast<std::size_t>(n_seg), SegmentVector::Zero());
    const Matrix6d& Hm = hermite();
    for (int k = 0; k < n_seg; ++k) {
      const double dt = pr.segments[k].duration;
      const Eigen::Vector3d scale(1.0, dt, dt * dt);  // d/ds = Δt d/dt
      const KnotSide &a = knots[k].right, &b = knots[k + 1].left;
      const int ma = knots[k].m, mb = knots[k + 1].m;
      T[k].setZero(kSeg, 3 * (ma + mb));
      const Eigen::Matrix<double, 6, 3> Ha = Hm.leftCols<3>() * scale.asDiagonal();
      const Eigen::Matrix<double, 6, 3> Hb = Hm.rightCols<3>() * scale.asDiagonal();
      for (int ax = 0; ax < 3; ++ax) {
        T[k].block(6 * ax, ax * ma, 6, ma) = Ha * a.S.leftCols(ma);
        T[k].block(6 * ax, 3 * ma + ax * mb, 6, mb) = Hb * b.S.leftCols(mb);
        t_seg[k].segment<6>(6 * ax) = Ha * a.s0.col(ax) + Hb * b.s0.col(ax);
      }
    }
  }

  // The chain QP's cost and its rows that do not change over the SQP: the overshoot band of
  // every sample (as Glin's) and the slacks' signs.
  void buildChain() {
    std::vector<int> sizes(knots.size());
    for (std::size_t j = 0; j < knots.size(); ++j) sizes[j] = 3 * knots[j].m;
    chain.reset(sizes, ns);
    for (std::size_t k = 0; k < T.size(); ++k) {
      const Eigen::MatrixXd& Tk = T[k];
      chain.addLinkCost(static_cast<int>(k), Tk.transpose() * H_seg[k] * Tk,
                        Tk.transpose() * (H_seg[k] * t_seg[k] + c_seg[k]));
    }
    for (int i = 0; i < ns; ++i) chain.addBorderCost(i, h_slack[i], c_slack[i]);
    Eigen::VectorXd a;
    for (const Sample& s : samples) {
      a = T[s.seg].middleRows<6>(12).transpose() * s.eta;
      const double z_off = s.eta.dot(t_seg[s.seg].segment<6>(12));
      for (double sign : {1.0, -1.0}) chain.addRow(s.seg, sign * a, slackZ() - nb, -1.0, sign * (s.pi.z() - z_off));
    }
    for (int i = 0; i < ns; ++i) chain.addRow(-1, Eigen::VectorXd(), i, -1.0, 0.0);
    chain.markRowsFixed();
  }

  void xiOfChain(const Eigen::VectorXd& x, Eigen::VectorXd& xi) const {
    xi.resize(nv);
    for (std::size_t k = 0; k < T.size(); ++k) {
      const int kk = static_cast<int>(k);
      xi.segment<kSeg>(kSeg * kk) = T[k] * x.segment(chain.offset(kk), chain.linkSize(kk)) + t_seg[k];
    }
    xi.tail(ns) = x.tail(ns);
  }

  // The ZMP rows linearized at (p_lin, p̈_lin), as the dense solveQp's, on the chain.
  bool solveChainQp(const std::vector<Eigen::Vector3d>& p_lin, const std::vector<Eigen::Vector3d>& a_lin,
                    Eigen::VectorXd& xi_qp) {
    chain.clearUnfixedRows();
    SegmentVector g_beta;
    Eigen::VectorXd a;
    forEachLinearizedRow(p_lin, a_lin, [&](std::size_t j, const Sample& s, const PolygonEdge&, double, double c0,
                                           const Eigen::Vector3d& gp, const Eigen::Vector3d& ga) {
      // p and p̈ are linear in β = T x + t: ∇_β = Σ_axes ∇_p c η + ∇_p̈ c η̈.
      for (int ax = 0; ax < 3; ++ax) g_beta.segment<6>(6 * ax) = gp[ax] * s.eta + ga[ax] * s.etadd;
      a = T[s.seg].transpose() * g_beta;
      chain.addRow(s.seg, a, s.slack - nb, -1.0, -c0 + gp.dot(p_lin[j]) + ga.dot(a_lin[j]) - g_beta.dot(t_seg[s.seg]));
    });
    // From the second iteration on, from the last QP's solution: the rows moved a little.
    ChainQp::Options qo;
    qo.warm_start = chain_warm;
    chain_warm = chain.solve(x_chain, qo).ok;
    if (!chain_warm && qo.warm_start) chain_warm = chain.solve(x_chain).ok;
    if (!chain_warm) return false;
    xiOfChain(x_chain, xi_qp);
    return true;
  }

  ComSolveInfo solveSqpChain(const ComOptions& o, const ComPlan* warm, double shift) {
    buildKnots(*problem, o);
    buildChain();
    chain.costMinimum(x_chain);
    x_chain.tail(ns).setZero();
    chain_warm = false;
    Eigen::VectorXd xi;
    xiOfChain(x_chain, xi);
    return sqp(o, warm, shift, std::move(xi),
               [&](const std::vector<Eigen::Vector3d>& p_lin, const std::vector<Eigen::Vector3d>& a_lin,
                   Eigen::VectorXd& xi_qp) { return solveChainQp(p_lin, a_lin, xi_qp); });
  }

  // --- SLSQP on NLopt ----------------------------------------------------------------------
  // The same reduced problem, in the variables z = Lᵀy that make the Hessian the identity:
  // SLSQP's quasi-Newton matrix starts as the identity, so it starts exact and stays nearly so
  // (only the dropped constraint curvature is left for it to learn).
  struct SlsqpData {
    Impl* self;
    Eigen::VectorXd gz;   // Linv_tᵀ cr
    Eigen::MatrixXd lin;  // linear rows in z, ≤ form
    Eigen::VectorXd lin0;
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> PL, AL;  // per sample, y → z
    Eigen::MatrixXd SL;                                            // slack rows of Linv_t
    Eigen::VectorXd y;
    int evaluations = 0;
  };

  ComSolveInfo solveSlsqp(const ComOptions& o) {
    ComSolveInfo info;
    const int n = nz + ns;
    SlsqpData d{this, Linv_t.transpose() * cr, {}, {}, {}, {}, {}, Eigen::VectorXd(n), 0};
    const int n_lin = static_cast<int>(Glin.rows());
    Eigen::MatrixXd Gy(n_lin, n);  // G ξ ≤ h in y
    Gy.leftCols(nz) = Glin.leftCols(nb) * Zb;
    Gy.rightCols(ns) = Glin.rightCols(ns);
    d.lin = Gy * Linv_t;
    d.lin0 = Glin.leftCols(nb) * bp - hlin;
    d.PL.resize(samples.size());
    d.AL.resize(samples.size());
    for (std::size_t j = 0; j < samples.size(); ++j) {
      d.PL[j] = PZ[j] * Linv_t.topRows(nz);
      d.AL[j] = AZ[j] * Linv_t.topRows(nz);
    }
    d.SL = Linv_t.bottomRows(ns);
    // Start at the equality-constrained minimum, z = Lᵀ y.
    const Eigen::VectorXd y0 = equalityMinimum();
    const Eigen::LLT<Eigen::MatrixXd> llt(Hr);
    Eigen::VectorXd z0 = llt.matrixU() * y0;
    std::vector<double> x(z0.data(), z0.data() + n);

    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_min_objective(
        [](unsigned nn, const double* zv, double* grad, void* data) {
          auto* dd = static_cast<SlsqpData*>(data);
          ++dd->evaluations;
          const Eigen::Map<const Eigen::VectorXd> z(zv, nn);
          if (grad != nullptr) Eigen::Map<Eigen::VectorXd>(grad, nn) = z + dd->gz;
          return 0.5 * z.squaredNorm() + dd->gz.dot(z);
        },
        &d);
    opt.add_inequality_mconstraint(
        [](unsigned m, double* result, unsigned nn, const double* zv, double* grad, void* data) {
          auto* dd = static_cast<SlsqpData*>(data);
          const Impl& s = *dd->self;
          const Eigen::Map<const Eigen::VectorXd> z(zv, nn);
          dd->y = s.Linv_t * z;
          const Eigen::VectorXd xi = s.xiOf(dd->y);
          const int nl = static_cast<int>(s.Glin.rows());
          Eigen::Map<Eigen::VectorXd> res(result, m);
          res.head(nl) = dd->lin * z + dd->lin0;
          using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
          Eigen::Map<RowMajor> G(grad, grad != nullptr ? m : 0, grad != nullptr ? nn : 0);
          if (grad != nullptr) G.topRows(nl) = dd->lin;
          int r = nl;
          s.forEachZmpRow(xi, [&](const Impl::ZmpRow& row) {
            res[r] = row.row;
            if (grad != nullptr)
              G.row(r) = row.grad_p.transpose() * dd->PL[row.sample] + row.grad_a.transpose() * dd->AL[row.sample] -
                         dd->SL.row(row.s->slack - s.nb);
            ++r;
          });
        },
        &d, std::vector<double>(static_cast<std::size_t>(n_lin + zmp_rows), 1e-9));
    opt.set_xtol_abs(o.tolerance);
    opt.set_ftol_abs(1e-12);
    opt.set_maxeval(20 * o.max_iterations);
    double f = 0.0;
    try {
      opt.optimize(x, f);
      info.ok = true;
    } catch (const nlopt::roundoff_limited&) {
      info.ok = true;  // converged as far as round-off allows
    } catch (const std::exception&) {
      info.ok = false;
    }
    info.iterations = d.evaluations;
    y = Linv_t * Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    return finish(info, xiOf(y));
  }

  ComSolveInfo finish(ComSolveInfo info, const Eigen::VectorXd& xi) {
    info.max_violation = hardViolation(xi);
    info.overshoot = xi[slackZ()];
    info.soft_used = xi.tail(ns - 1).sum();
    info.cost = objective(xi);
    solution = xi;
    return info;
  }

  void writePlan(ComPlan& plan) const {
    const ComProblem& pr = *problem;
    plan.segments.resize(pr.segments.size());
    plan.p0 = pr.p0;
    plan.v0 = pr.v0;
    plan.g = g;
    plan.ends_in_flight = pr.ends_in_flight;
    double t = 0.0;
    for (std::size_t k = 0; k < pr.segments.size(); ++k) {
      const double dt = pr.segments[k].duration;
      t += pr.segments[k].flight_before;
      ComPlanSegment& s = plan.segments[k];
      s.start = t;
      s.duration = dt;
      for (int ax = 0; ax < 3; ++ax)
        for (int i = 0; i < 6; ++i)
          s.alpha(ax, i) = solution[kSeg * static_cast<int>(k) + 6 * ax + i] / std::pow(dt, 5 - i);
      t += dt;
    }
  }

  Eigen::VectorXd solution;
};

ComMotionOptimizer::ComMotionOptimizer(ComSolverKind kind, const ComOptions& options)
    : kind_(kind), options_(options), impl_(std::make_unique<Impl>()) {}

ComMotionOptimizer::~ComMotionOptimizer() = default;

double ComMotionOptimizer::zmpGradientError(const ComProblem& problem, double scale, unsigned seed) {
  Impl& m = *impl_;
  m.build(problem, options_, true);
  if (!m.eliminate()) return std::numeric_limits<double>::infinity();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::VectorXd y = m.equalityMinimum();
  for (int i = 0; i < y.size(); ++i) y[i] += scale * n01(rng);
  // Analytic rows: the SQP's linearization at y, as CI = −∂(row)/∂y.
  std::vector<Eigen::Vector3d> p(m.samples.size()), a(m.samples.size());
  const Eigen::VectorXd xi = m.xiOf(y);
  for (std::size_t j = 0; j < m.samples.size(); ++j) m.stateAt(m.samples[j], xi, p[j], a[j]);
  m.solveQp(p, a);
  const int n_lin = static_cast<int>(m.Glin.rows());
  auto rows = [&](const Eigen::VectorXd& yy) {
    Eigen::VectorXd r(m.zmp_rows);
    int k = 0;
    m.forEachZmpRow(m.xiOf(yy), [&](const Impl::ZmpRow& z) { r[k++] = z.row; });
    return r;
  };
  double worst = 0.0;
  const double h = 1e-6;
  for (int i = 0; i < y.size(); ++i) {
    Eigen::VectorXd yp = y, ym = y;
    yp[i] += h;
    ym[i] -= h;
    const Eigen::VectorXd fd = (rows(yp) - rows(ym)) / (2 * h);
    const Eigen::VectorXd an = -m.CI.block(n_lin, i, m.zmp_rows, 1);
    worst = std::max(worst, (fd - an).lpNorm<Eigen::Infinity>() / (1.0 + an.lpNorm<Eigen::Infinity>()));
  }
  return worst;
}

ComSolveInfo ComMotionOptimizer::solve(const ComProblem& problem, ComPlan& plan, const ComPlan* warm,
                                       double warm_shift) {
  ComSolveInfo info;
  if (problem.segments.empty()) return info;
  for (const ComSegmentSpec& s : problem.segments)
    if (!(s.duration > 1e-3) || !(s.flight_before >= 0.0)) return info;
  if (!problem.p0.allFinite() || !problem.v0.allFinite() || !problem.v_ref.allFinite() ||
      !std::isfinite(problem.yaw_rate))
    return info;
  const bool dense = kind_ != ComSolverKind::kSqpChain;
  impl_->build(problem, options_, dense);
  if (dense && !impl_->eliminate()) return info;
  switch (kind_) {
    case ComSolverKind::kSqpChain:
      info = impl_->solveSqpChain(options_, warm, warm_shift);
      break;
    case ComSolverKind::kSqpEiquadprog:
      info = impl_->solveSqp(options_, warm, warm_shift);
      break;
    case ComSolverKind::kSlsqpNlopt:
      info = impl_->solveSlsqp(options_);
      break;
  }
  if (info.ok) impl_->writePlan(plan);
  return info;
}

}  // namespace pronk::planning
