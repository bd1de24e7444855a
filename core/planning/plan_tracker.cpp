#include "core/planning/plan_tracker.hpp"

#include <algorithm>

#include "core/planning/swing.hpp"

namespace pronk::planning {

PlanTracker::PlanTracker(const model::Robot& robot, const Eigen::Vector3d& p_BC, double load_ramp, double max_age,
                         double dt)
    : robot_(robot), p_BC_(p_BC), load_ramp_(load_ramp), max_age_(max_age), dt_(dt) {
  reset();
}

void PlanTracker::reset() {
  planned_stance_ = {true, true, true, true};
  touch_down_s_.fill(-1e9);
}

bool PlanTracker::track(const Plan* p, double now_s, wbc::WbcReference& ref) {
  if (p == nullptr || now_s - p->t0 > max_age_) return false;
  const double t = now_s - p->t0;
  const ComState c = p->com.at(t);
  ref.yaw = p->yaw0 + p->yaw_rate * t;
  ref.terrain_normal = p->groundNormal();
  const Eigen::Matrix3d R = p->baseOrientation(t);
  const Eigen::Vector3d w(0, 0, p->yaw_rate);
  const Eigen::Vector3d r_BC = R * p_BC_;
  ref.p_WB = c.p - r_BC;
  ref.v_WB = c.v - w.cross(r_BC);
  ref.a_WB = c.a - w.cross(w.cross(r_BC));
  ref.q_WB = Eigen::Quaterniond(R);
  ref.w_WB = w;
  ref.dw_WB.setZero();
  for (int f = 0; f < model::kLegs; ++f) {
    const bool st = p->inStance(f, t);
    if (st && !planned_stance_[f]) touch_down_s_[f] = now_s;
    planned_stance_[f] = st;
    ref.stance[f] = st;
    if (st) {
      const double since = now_s - touch_down_s_[f], until = p->nextLiftOff(f, t) - t;
      ref.load[f] = std::clamp(std::min(since, until) / load_ramp_, 0.0, 1.0);
    } else {
      const FootState fs = swingState(p->legs[f].swing, t);
      ref.p_foot[f] = model::footCentre(robot_.config, fs.p);
      ref.v_foot[f] = fs.v;
      ref.a_foot[f] = fs.a;
    }
  }
  return true;
}

bool PlanTracker::jointTargets(const Plan& plan, double now_s, Eigen::VectorXd& q, Eigen::VectorXd& q_next) const {
  const double t = now_s - plan.t0;
  return plan.jointTargets(t, q) && plan.jointTargets(t + dt_, q_next);
}

}  // namespace pronk::planning
