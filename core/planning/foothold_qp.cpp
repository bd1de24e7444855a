#include "core/planning/foothold_qp.hpp"

#include <eiquadprog/eiquadprog-fast.hpp>

#include <cmath>
#include <stdexcept>

namespace pronk::planning {

FootholdReferences footholdReferences(const FootholdProblem& p, int leg) {
  const FootholdLeg& l = p.legs[leg];
  FootholdReferences r;
  r.default_foothold = l.hip_xy + l.stance_offset + l.default_shift;
  // Symmetric about the hip over the stance: the foot lands half a stance ahead of it.
  r.velocity = l.hip_xy + l.stance_offset + 0.5 * l.stance_duration * l.v_ref;
  // Capture-point style: faster than asked, step further.
  r.pendulum = r.default_foothold + p.pendulum_gain * (l.hip_velocity - l.v_ref) * std::sqrt(p.pendulum_height / p.gravity);
  return r;
}

FootholdOptimizer::FootholdOptimizer(int polygon_vertices, const FootholdWeights& weights)
    : np_(polygon_vertices),
      w_(weights),
      H_(Eigen::MatrixXd::Zero(kVariables, kVariables)),
      CE_(0, kVariables),
      CI_(Eigen::MatrixXd::Zero(model::kLegs * polygon_vertices, kVariables)),
      g_(kVariables),
      ce0_(0),
      ci0_(model::kLegs * polygon_vertices),
      x_(kVariables),
      qp_(std::make_unique<eiquadprog::solvers::EiquadprogFast>()) {
  if (polygon_vertices < 3) throw std::invalid_argument("FootholdOptimizer: a polygon needs 3 vertices or more");
  qp_->reset(kVariables, 0, static_cast<std::size_t>(model::kLegs * polygon_vertices));
}

FootholdOptimizer::~FootholdOptimizer() = default;

double FootholdOptimizer::reachRadius(const FootholdProblem& p, int leg) {
  return reachRadius(p.max_leg_length, p.legs[leg].hip_height);
}

double FootholdOptimizer::reachRadius(double l, double h) {
  return std::max(0.01, std::sqrt(std::max(0.0, l * l - h * h)));
}

// Edge k of the polygon with vertices at angles 2πk/np on the circle: outward normal
// (cos θ, sin θ) with θ the edge's middle angle, at the apothem R cos(π/np) from the hip; inside
// is out·(x − hip) ≤ apothem.
Eigen::Vector2d FootholdOptimizer::edgeNormal(int k) const {
  const double th = 2 * M_PI * (k + 0.5) / np_;
  return {std::cos(th), std::sin(th)};
}

double FootholdOptimizer::apothem(const FootholdProblem& p, int leg) const {
  return reachRadius(p, leg) * std::cos(M_PI / np_);
}

double FootholdOptimizer::reachMargin(const FootholdProblem& p, int leg, const Eigen::Vector2d& x) const {
  double m = 1e9;
  for (int k = 0; k < np_; ++k) m = std::min(m, apothem(p, leg) - edgeNormal(k).dot(x - p.legs[leg].hip_xy));
  return m;
}

bool FootholdOptimizer::solve(const FootholdProblem& p) {
  H_.setZero();
  for (int leg = 0; leg < model::kLegs; ++leg) {
    const FootholdReferences r = footholdReferences(p, leg);
    double w = w_.default_foothold + w_.velocity + w_.pendulum;
    Eigen::Vector2d target =
        w_.default_foothold * r.default_foothold + w_.velocity * r.velocity + w_.pendulum * r.pendulum;
    if (p.legs[leg].previous) {
      w += w_.previous;
      target += w_.previous * *p.legs[leg].previous;
    }
    // ½ Σ w_i ‖x − p_i‖² = ½ w ‖x‖² − (Σ w_i p_i)ᵀ x + const.
    H_.block<2, 2>(2 * leg, 2 * leg) = w * Eigen::Matrix2d::Identity();
    g_.segment<2>(2 * leg) = -target;
    for (int k = 0; k < np_; ++k) {
      // out·(x − hip) ≤ apothem  ⇔  −out·x + (apothem + out·hip) ≥ 0.
      const Eigen::Vector2d out = edgeNormal(k);
      const int row = leg * np_ + k;
      CI_.row(row).setZero();
      CI_.block<1, 2>(row, 2 * leg) = -out.transpose();
      ci0_[row] = apothem(p, leg) + out.dot(p.legs[leg].hip_xy);
    }
  }
  x_.setZero();
  const bool ok = qp_->solve_quadprog(H_, g_, CE_, ce0_, CI_, ci0_, x_) == eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL;
  for (int leg = 0; leg < model::kLegs; ++leg) {
    if (ok) {
      footholds_[leg] = x_.segment<2>(2 * leg);
    } else {  // fall back to under the hip, which is always reachable
      footholds_[leg] = p.legs[leg].hip_xy;
    }
  }
  return ok;
}

}  // namespace pronk::planning
