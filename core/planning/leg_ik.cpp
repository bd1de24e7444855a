#include "core/planning/leg_ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pronk::planning {

LegIk::LegIk(const model::Robot& robot) : robot_(robot), q_j_(robot.config.nominal_joints) {
  for (const model::Leg& l : robot.config.legs) {
    if (l.joints.size() != 3) throw std::invalid_argument("LegIk: leg '" + l.name + "' has not 3 joints");
    LegChain c{model::frameChain(robot.model, l.foot_frame), {}, {}, {}, {}, {}};
    c.J_chain.setZero(3, static_cast<Eigen::Index>(c.chain.bodies.size()));
    c.axes.setZero(3, c.J_chain.cols());
    for (int k = 0; k < 3; ++k) {
      const int body = robot.model.joint_body[static_cast<std::size_t>(l.joints[k])];
      const auto it = std::find(c.chain.bodies.begin(), c.chain.bodies.end(), body);
      if (it == c.chain.bodies.end())
        throw std::invalid_argument("LegIk: joint '" + robot.model.joint_names[l.joints[k]] + "' of leg '" + l.name +
                                    "' does not move its foot");
      c.column[k] = static_cast<int>(it - c.chain.bodies.begin());
      const model::JointLimits& lim = robot.config.joint_limits[static_cast<std::size_t>(l.joints[k])];
      c.q_min[k] = lim.q_min;
      c.q_max[k] = lim.q_max;
    }
    legs_.push_back(std::move(c));
  }
}

LegIk::LegChain& LegIk::legChain(int leg) {
  if (leg < 0 || leg >= static_cast<int>(legs_.size())) throw std::invalid_argument("LegIk: leg index out of range");
  return legs_[static_cast<std::size_t>(leg)];
}

Eigen::Vector3d LegIk::foot(LegChain& l, int leg, const Eigen::Vector3d& q_leg, Eigen::Matrix3d* J) {
  const model::Leg& cfg = robot_.config.legs[static_cast<std::size_t>(leg)];
  for (int k = 0; k < 3; ++k) q_j_[cfg.joints[k]] = q_leg[k];
  if (J == nullptr) return model::chainFramePosition(robot_.model, l.chain, q_j_);
  const Eigen::Vector3d p = model::chainFramePosition(robot_.model, l.chain, q_j_, l.J_chain, l.axes);
  for (int k = 0; k < 3; ++k) J->col(k) = l.J_chain.col(l.column[k]);
  return p;
}

Eigen::Vector3d LegIk::foot(LegChain& l, int leg, const Eigen::Vector3d& q_leg, const Eigen::Vector3d& target,
                            Eigen::Matrix3d& J, Eigen::Matrix3d& H) {
  const Eigen::Vector3d p = foot(l, leg, q_leg, &J);
  const Eigen::Vector3d r = p - target;
  H.noalias() = J.transpose() * J;
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      // ∂²p/∂q_a∂q_b = axis of the joint nearer the base × Jacobian column of the other.
      const int ca = l.column[a], cb = l.column[b];
      const Eigen::Vector3d d2 = ca <= cb ? Eigen::Vector3d(l.axes.col(ca).cross(l.J_chain.col(cb)))
                                          : Eigen::Vector3d(l.axes.col(cb).cross(l.J_chain.col(ca)));
      H(a, b) += r.dot(d2);
      if (b != a) H(b, a) = H(a, b);
    }
  }
  return p;
}

Eigen::Vector3d LegIk::footPosition(int leg, const Eigen::Vector3d& q_leg) {
  return foot(legChain(leg), leg, q_leg, nullptr);
}

// Projected, damped Newton: a joint at a bound whose gradient pushes it outward is held there
// for the step (so an unreachable target ends at the nearest reachable point with the limiting
// joints on their bounds); the Hessian is damped until it is positive definite and the clamped
// step lowers ½‖p(q) − p_BF‖² (Levenberg–Marquardt).
double LegIk::solve(int leg, const Eigen::Vector3d& p_BF, Eigen::Ref<Eigen::Vector3d> q_leg) {
  LegChain& l = legChain(leg);
  if (!p_BF.allFinite()) return std::numeric_limits<double>::infinity();
  Eigen::Vector3d x;
  for (int k = 0; k < 3; ++k)
    x[k] = std::isfinite(q_leg[k]) ? std::clamp(q_leg[k], l.q_min[k], l.q_max[k]) : 0.5 * (l.q_min[k] + l.q_max[k]);
  Eigen::Matrix3d J, H;
  Eigen::Vector3d r = foot(l, leg, x, p_BF, J, H) - p_BF;
  double cost = 0.5 * r.squaredNorm();
  double mu = 1e-9;
  // Gauss–Newton (JᵀJ) while the residual shrinks fast, as it does toward a reachable point: it
  // stays on the guess's branch of the leg. Where it slows to linear convergence (the residual
  // does not vanish: out of reach), the exact Hessian from then on.
  bool exact = false;
  for (int it = 0; it < max_iterations && cost > 1e-30; ++it) {
    Eigen::Vector3d g = J.transpose() * r;
    const Eigen::Matrix3d JtJ = J.transpose() * J;
    Eigen::Matrix3d Hf = exact ? H : JtJ;
    int free = 0;
    for (int k = 0; k < 3; ++k) {
      if ((x[k] <= l.q_min[k] && g[k] > 0.0) || (x[k] >= l.q_max[k] && g[k] < 0.0)) {
        g[k] = 0.0;
        Hf.row(k).setZero();
        Hf.col(k).setZero();
        Hf(k, k) = 1.0;
      } else {
        ++free;
      }
    }
    if (free == 0 || g.norm() < 1e-15) break;
    const double scale = std::max(JtJ.diagonal().maxCoeff(), 1e-12);
    bool accepted = false, converged = false;
    for (int trial = 0; trial < 30 && !accepted; ++trial) {
      Eigen::Matrix3d A = Hf;
      A.diagonal().array() += mu * scale;
      const Eigen::LLT<Eigen::Matrix3d> llt(A);
      if (llt.info() != Eigen::Success) {
        mu = std::max(10.0 * mu, 1e-6);
        continue;
      }
      const Eigen::Vector3d step = -llt.solve(g);
      Eigen::Vector3d x_new;
      for (int k = 0; k < 3; ++k) x_new[k] = std::clamp(x[k] + step[k], l.q_min[k], l.q_max[k]);
      Eigen::Matrix3d J_new, H_new;
      const Eigen::Vector3d r_new = foot(l, leg, x_new, p_BF, J_new, H_new) - p_BF;
      const double cost_new = 0.5 * r_new.squaredNorm();
      if (cost_new < cost) {
        accepted = true;
        converged = (x_new - x).norm() < 1e-14;
        exact = exact || cost_new > 0.25 * cost;
        x = x_new;
        r = r_new;
        J = J_new;
        H = H_new;
        cost = cost_new;
        mu = std::max(mu / 10.0, 1e-12);
      } else {
        mu = std::max(10.0 * mu, 1e-9);
      }
    }
    if (!accepted || converged) break;
  }
  q_leg = x;
  return r.norm();
}

}  // namespace pronk::planning
