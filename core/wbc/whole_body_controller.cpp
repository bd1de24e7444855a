#include "core/wbc/whole_body_controller.hpp"

#include <stdexcept>

#include "core/model/algorithms.hpp"

namespace pronk::wbc {

const char* levelName(WbcLevel level) {
  switch (level) {
    case kDynamics:
      return "dynamics";
    case kContacts:
      return "contacts";
    case kLimits:
      return "limits";
    case kMotion:
      return "motion";
    case kForces:
      return "forces";
    case kLevelCount:
      break;
  }
  return "?";
}

WholeBodyController::WholeBodyController(const model::Robot& robot, const WbcGains& gains)
    : robot_(robot),
      gains_(gains),
      data_(robot.model),
      base_frame_(robot.model.frameIndex(robot.model.body_names[0])),
      feet_(static_cast<int>(robot.config.legs.size())),
      levels_{TaskLevel{levelName(kDynamics), {&eom_}}, TaskLevel{levelName(kContacts), {&stance_still_}},
              TaskLevel{levelName(kLimits), {&friction_, &torque_limits_}},
              TaskLevel{levelName(kMotion), {&base_linear_, &base_angular_, &swing_feet_}},
              TaskLevel{levelName(kForces), {&least_forces_}}},
      J_foot_(3 * model::kLegs, robot.model.nu),
      J_base_(6, robot.model.nu) {
  if (feet_ > model::kLegs) throw std::invalid_argument("WholeBodyController: at most 4 feet");
  const int nu = robot.model.nu, nj = robot.model.nj;
  for (const model::Leg& l : robot.config.legs) foot_frames_.push_back(l.foot_frame);
  for (int j = 0; j < nj; ++j) effort_.push_back(robot.config.joint_limits[static_cast<std::size_t>(j)].effort);
  for (int nc = 0; nc <= feet_; ++nc) {
    std::vector<LevelShape> shapes;
    for (const TaskLevel& l : levels_) shapes.push_back(l.shape(nc, feet_, nj));
    solvers_.push_back(std::make_unique<HierarchicalQp>(nu + 3 * nc, shapes));
  }
  J_foot_.setZero();
  out_.u_dot = Eigen::VectorXd::Zero(nu);
  out_.tau = Eigen::VectorXd::Zero(nj);
  out_.commands.resize(static_cast<std::size_t>(nj));
  for (auto& f : out_.force) f.setZero();
}

WholeBodyController::~WholeBodyController() = default;

const WbcOutput& WholeBodyController::update(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                             const WbcReference& ref) {
  model::computeAll(robot_.model, data_, q, u);
  return update(data_, q, u, ref);
}

const WbcOutput& WholeBodyController::update(const model::Data& data, const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& u, const WbcReference& ref) {
  const model::Model& m = robot_.model;
  const int nu = m.nu, nj = m.nj;
  int nc = 0;
  for (int f = 0; f < feet_; ++f) {
    stance_index_[f] = ref.stance[f] ? nc++ : -1;
    const int frame = robot_.config.legs[static_cast<std::size_t>(f)].foot_frame;
    model::frameTranslationJacobian(m, data, frame, J_foot_.middleRows(3 * f, 3));
    drift_foot_.segment<3>(3 * f) = model::frameDrift(m, data, frame).head<3>();
  }
  model::frameJacobian(m, data, base_frame_, model::ReferenceFrame::kLocalWorldAligned, J_base_);
  HierarchicalQp& qp = *solvers_[nc];
  last_nc_ = nc;
  TaskInputs in;
  in.model = &m;
  in.data = &data;
  in.ref = &ref;
  in.gains = &gains_;
  in.u = &u;
  in.feet = feet_;
  in.stance_feet = nc;
  in.stance_index = &stance_index_;
  in.foot_frames = foot_frames_.data();
  in.effort = effort_.data();
  in.J_foot = &J_foot_;
  in.drift_foot = &drift_foot_;
  in.J_base = &J_base_;
  in.v_base.noalias() = J_base_ * u;
  in.drift_base = model::frameDrift(m, data, base_frame_);
  in.base_frame = base_frame_;
  // The motion level's linear rows: the CoM's or the base's, as the reference asks (3 rows each).
  levels_[kMotion].tasks[0] = ref.track_com ? static_cast<const Task*>(&com_motion_) : &base_linear_;
  for (int k = 0; k < kLevelCount; ++k) levels_[k].fill(in, qp.levels()[k]);
  out_.status = qp.solve();

  const Eigen::VectorXd& x = qp.x();
  out_.u_dot = x.head(nu);
  out_.tau.noalias() = data.M.bottomRows(nj) * out_.u_dot;
  out_.tau += data.h.tail(nj);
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
