#include "core/wbc/whole_body_controller.hpp"

#include <stdexcept>

#include "core/model/algorithms.hpp"

namespace pronk::wbc {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Two unit tangents completing the terrain normal to a right-handed frame.
void tangents(const Vector3d& n, Vector3d& t1, Vector3d& t2) {
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  t1 = (a - a.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

std::vector<LevelShape> shapes(int nc, int feet, int nj) {
  return {{6, 0}, {3 * nc, 0}, {0, 6 * nc + 2 * nj}, {6 + 3 * (feet - nc), 0}, {3 * nc, 0}};
}

}  // namespace

WholeBodyController::WholeBodyController(const model::Robot& robot, const WbcGains& gains)
    : robot_(robot),
      gains_(gains),
      data_(robot.model),
      base_frame_(robot.model.frameIndex(robot.model.body_names[0])),
      feet_(static_cast<int>(robot.config.legs.size())),
      J_foot_(3 * kMaxFeet, robot.model.nu),
      J_base_(6, robot.model.nu) {
  if (feet_ > kMaxFeet) throw std::invalid_argument("WholeBodyController: at most 4 feet");
  const int nu = robot.model.nu, nj = robot.model.nj;
  for (int nc = 0; nc <= feet_; ++nc) {
    solvers_.push_back(std::make_unique<HierarchicalQp>(nu + 3 * nc, shapes(nc, feet_, nj)));
  }
  J_foot_.setZero();
  out_.u_dot = Eigen::VectorXd::Zero(nu);
  out_.tau = Eigen::VectorXd::Zero(nj);
  out_.commands.resize(static_cast<std::size_t>(nj));
  for (auto& f : out_.force) f.setZero();
}

WholeBodyController::~WholeBodyController() = default;

void WholeBodyController::fill(HierarchicalQp& qp, const Eigen::VectorXd& u, const WbcReference& ref, int nc) {
  const model::Model& m = robot_.model;
  const int nu = m.nu, nj = m.nj;
  const model::Data& d = data_;
  std::vector<Level>& L = qp.levels();

  // 1. Floating-base equations of motion.
  L[0].A.setZero();
  L[0].A.leftCols(nu) = d.M.topRows<6>();
  L[0].b = -d.h.head<6>();
  // 2. Stance feet do not move.  3. Friction pyramid, normal-force bounds.  5. Least forces.
  L[1].A.setZero();
  L[2].D.setZero();
  L[4].A.setZero();
  L[4].b.setZero();
  Vector3d t1, t2;
  const Vector3d& n = ref.terrain_normal;
  tangents(n, t1, t2);
  const double mu = gains_.friction;
  const double weight = m.total_mass * m.gravity_W.norm();
  for (int f = 0; f < feet_; ++f) {
    const int s = stance_index_[f];
    if (s < 0) continue;
    const int c = nu + 3 * s;
    L[0].A.block(0, c, 6, 3) = -J_foot_.block(3 * f, 0, 3, 6).transpose();
    L[1].A.block(3 * s, 0, 3, nu) = J_foot_.middleRows(3 * f, 3);
    L[1].b.segment<3>(3 * s) = -drift_foot_.segment<3>(3 * f);
    const int r = 6 * s;
    L[2].D.block<1, 3>(r + 0, c) = (t1 - mu * n).transpose();
    L[2].D.block<1, 3>(r + 1, c) = -(t1 + mu * n).transpose();
    L[2].D.block<1, 3>(r + 2, c) = (t2 - mu * n).transpose();
    L[2].D.block<1, 3>(r + 3, c) = -(t2 + mu * n).transpose();
    L[2].D.block<1, 3>(r + 4, c) = -n.transpose();
    L[2].D.block<1, 3>(r + 5, c) = n.transpose();
    const double load = std::clamp(ref.load[f], 0.0, 1.0);
    L[2].f.segment<4>(r).setZero();
    L[2].f[r + 4] = -gains_.min_normal_force * load;
    L[2].f[r + 5] = gains_.max_normal_force_factor * weight * load;
    L[4].A.block<3, 3>(3 * s, c).setIdentity();
  }
  // Joint torque limits: τ_min − h_j ≤ [M_j  −J_s,jᵀ] ξ ≤ τ_max − h_j.
  const int t0 = 6 * nc;
  for (int j = 0; j < nj; ++j) {
    auto up = L[2].D.row(t0 + 2 * j);
    up.head(nu) = d.M.row(6 + j);
    for (int f = 0; f < feet_; ++f) {
      const int s = stance_index_[f];
      if (s >= 0) up.segment<3>(nu + 3 * s) = -J_foot_.block(3 * f, 6 + j, 3, 1).transpose();
    }
    L[2].D.row(t0 + 2 * j + 1) = -up;
    const double limit = robot_.config.joint_limits[static_cast<std::size_t>(j)].effort;
    L[2].f[t0 + 2 * j] = limit - d.h[6 + j];
    L[2].f[t0 + 2 * j + 1] = limit + d.h[6 + j];
  }

  // 4. Motion tracking in the control frame C (yaw of the heading; PD gains per C axis).
  const Matrix3d Ct = Eigen::AngleAxisd(ref.yaw, Vector3d::UnitZ()).toRotationMatrix().transpose();
  L[3].A.setZero();
  const model::Vector6d v_base = J_base_ * u;
  const model::Vector6d drift_base = model::frameDrift(m, d, base_frame_);
  const Vector3d p = d.p_WF[base_frame_];
  const Vector3d a_lin = Ct * ref.a_WB + gains_.base_kd.cwiseProduct(Ct * (ref.v_WB - v_base.head<3>())) +
                         gains_.base_kp.cwiseProduct(Ct * (ref.p_WB - p));
  L[3].A.block(0, 0, 3, nu).noalias() = Ct * J_base_.topRows<3>();
  L[3].b.head<3>() = a_lin - Ct * drift_base.head<3>();
  const Eigen::AngleAxisd err(ref.q_WB.toRotationMatrix() * d.R_WF[base_frame_].transpose());
  const Vector3d e = err.angle() * err.axis();
  const Vector3d a_ang = Ct * ref.dw_WB + gains_.orientation_kd.cwiseProduct(Ct * (ref.w_WB - v_base.tail<3>())) +
                         gains_.orientation_kp.cwiseProduct(Ct * e);
  L[3].A.block(3, 0, 3, nu).noalias() = Ct * J_base_.bottomRows<3>();
  L[3].b.segment<3>(3) = a_ang - Ct * drift_base.tail<3>();
  int row = 6;
  for (int f = 0; f < feet_; ++f) {
    if (stance_index_[f] >= 0) continue;
    const int frame = robot_.config.legs[static_cast<std::size_t>(f)].foot_frame;
    const Vector3d v = J_foot_.middleRows(3 * f, 3) * u;
    L[3].A.block(row, 0, 3, nu) = J_foot_.middleRows(3 * f, 3);
    L[3].b.segment<3>(row) = ref.a_foot[f] + gains_.swing_kd * (ref.v_foot[f] - v) +
                             gains_.swing_kp * (ref.p_foot[f] - d.p_WF[frame]) - drift_foot_.segment<3>(3 * f);
    row += 3;
  }
}

const WbcOutput& WholeBodyController::update(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                             const WbcReference& ref) {
  const model::Model& m = robot_.model;
  const int nu = m.nu, nj = m.nj;
  model::computeAll(m, data_, q, u);
  int nc = 0;
  for (int f = 0; f < feet_; ++f) {
    stance_index_[f] = ref.stance[f] ? nc++ : -1;
    const int frame = robot_.config.legs[static_cast<std::size_t>(f)].foot_frame;
    model::frameTranslationJacobian(m, data_, frame, J_foot_.middleRows(3 * f, 3));
    drift_foot_.segment<3>(3 * f) = model::frameDrift(m, data_, frame).head<3>();
  }
  model::frameJacobian(m, data_, base_frame_, model::ReferenceFrame::kLocalWorldAligned, J_base_);
  HierarchicalQp& qp = *solvers_[nc];
  last_nc_ = nc;
  fill(qp, u, ref, nc);
  out_.status = qp.solve();

  const Eigen::VectorXd& x = qp.x();
  out_.u_dot = x.head(nu);
  out_.tau.noalias() = data_.M.bottomRows(nj) * out_.u_dot;
  out_.tau += data_.h.tail(nj);
  for (int f = 0; f < feet_; ++f) {
    const int s = stance_index_[f];
    if (s < 0) {
      out_.force[f].setZero();
      continue;
    }
    out_.force[f] = x.segment<3>(nu + 3 * s);
    out_.tau.noalias() -= J_foot_.block(3 * f, 6, 3, nj).transpose() * out_.force[f];
  }
  const double T = gains_.command_lookahead;
  for (int j = 0; j < nj; ++j) {
    JointCommand& c = out_.commands[static_cast<std::size_t>(j)];
    const double qd = u[6 + j], qdd = out_.u_dot[6 + j];
    c.q_des = q[7 + j] + T * qd + 0.5 * T * T * qdd;
    c.qd_des = qd + T * qdd;
    c.tau_ff = out_.tau[j];
    c.kp = gains_.joint_kp;
    c.kd = gains_.joint_kd;
  }
  return out_;
}

}  // namespace pronk::wbc
