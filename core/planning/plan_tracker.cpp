#include "core/planning/plan_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "core/planning/swing.hpp"

namespace pronk::planning {

PlanTracker::PlanTracker(const model::Robot& robot, const Eigen::Vector3d& p_BC, double load_ramp, double max_age,
                         double dt, const TouchDownSearch& search, bool track_com)
    : robot_(robot),
      p_BC_(p_BC),
      load_ramp_(load_ramp),
      max_age_(max_age),
      dt_(dt),
      search_(search),
      track_com_(track_com) {
  reset();
}

void PlanTracker::reset() {
  holdStance();
  touch_down_s_.fill(-1e9);
}

void PlanTracker::holdStance() {
  plan_stance_ = {true, true, true, true};
  searching_ = {false, false, false, false};
  lower_ = 0.0;
}

bool PlanTracker::track(const Plan* p, double now_s, const FeetSensed& feet, wbc::WbcReference& ref) {
  if (p == nullptr || now_s - p->t0 > max_age_) return false;
  const double t = now_s - p->t0;
  const ComState c = p->com.at(t);
  ref.yaw = p->yaw0 + p->yaw_rate * t;
  ref.terrain_normal = p->groundNormal();
  const Eigen::Matrix3d R = p->baseOrientation(t);
  const Eigen::Vector3d w(0, 0, p->yaw_rate);
  const Eigen::Vector3d r_BC = R * p_BC_;
  ref.p_WB = c.p - r_BC;
  if (p->t0 != plan_t0_) {
    // A new plan starts from the state measured, which has the base as far down as it came:
    // the lowering goes on from where the base's reference was, never above the plan.
    plan_t0_ = p->t0;
    lower_ = std::clamp(ref.p_WB.z() - ref_z_, 0.0, lower_);
  }
  ref.v_WB = c.v - w.cross(r_BC);
  ref.a_WB = c.a - w.cross(w.cross(r_BC));
  // The CoM the plan is made for, if the WBC tracks it; the base's reference, at the nominal
  // offset from it, is what the lowering and the telemetry read either way.
  ref.track_com = track_com_;
  ref.p_WC = c.p;
  ref.v_WC = c.v;
  ref.a_WC = c.a;
  ref.q_WB = Eigen::Quaterniond(R);
  ref.w_WB = w;
  ref.dw_WB.setZero();
  bool lowering = false;  // a foot searching at its reach this tick
  for (int f = 0; f < model::kLegs; ++f) {
    const bool st = p->inStance(f, t);
    if (st && !plan_stance_[f]) {  // the planned touch-down
      touch_down_s_[f] = now_s;
      searching_[f] = search_.depth > 0.0;
      search_start_s_[f] = now_s;
      search_from_[f] = ref.p_foot[f];  // the swing's last target
    }
    plan_stance_[f] = st;
    double depth = 0.0;
    if (searching_[f]) {
      const double searched = now_s - search_start_s_[f];
      depth = std::min(search_.speed * searched, search_.depth);
      bool moving = true, at_reach = false;  // the target: moving down; held at the reach
      if (search_.max_leg_length > 0.0) {
        // Within reach: (Δz + depth)² + |Δxy|² ≤ L², Δ the planned foot from the hip.
        const Eigen::Vector3d d = search_from_[f] - feet.p_WH[f];
        const double L = search_.reach * search_.max_leg_length;
        const double within = std::sqrt(std::max(0.0, L * L - d.head<2>().squaredNorm())) + d.z();
        if (depth >= within) moving = false;
        depth = std::clamp(within, 0.0, depth);
      }
      bool stopped = searched >= search_.settle && feet.v_WF[f].z() > -search_.stall * search_.speed;
      if (!moving && depth > 0.0 && search_.lower_speed > 0.0 && lower_ < search_.lower_max) {
        // At its reach below the foothold: held there while the base comes down. The foot moves
        // with its hip, as slowly as a foot at rest would, so only the ground holding it above
        // its target says it has landed (a foot still catching up with it moves down faster).
        // A foothold already out of reach is loaded at once, as without lowering.
        at_reach = true;
        moving = true;
        stopped = stopped && feet.p_WF[f].z() - (search_from_[f].z() - depth) > search_.landed_gap;
      }
      if (!st || stopped || !moving || depth >= search_.depth) {  // lifted again, found the ground, or gave up
        searching_[f] = false;
        touch_down_s_[f] = now_s;
      }
      if (searching_[f]) {
        ref.p_foot[f] = search_from_[f] - Eigen::Vector3d(0, 0, depth);
        ref.v_foot[f] = Eigen::Vector3d(0, 0, at_reach ? -search_.lower_speed : -search_.speed);
        ref.a_foot[f].setZero();
        lowering = lowering || at_reach;
      }
    }
    const bool down = st && !searching_[f];
    ref.stance[f] = down;
    if (down) {
      const double since = now_s - touch_down_s_[f], until = p->nextLiftOff(f, t) - t;
      ref.load[f] = std::clamp(std::min(since, until) / load_ramp_, 0.0, 1.0);
    } else if (!searching_[f]) {
      const FootState fs = swingState(p->legs[f].swing, t);
      ref.p_foot[f] = model::footCentre(robot_.config, fs.p);
      ref.v_foot[f] = fs.v;
      ref.a_foot[f] = fs.a;
    }
  }
  // The position only: each re-plan starts from the velocity measured and carries a descent on,
  // so a velocity feed-forward here compounds into a fall.
  if (lowering) lower_ = std::min(search_.lower_max, lower_ + search_.lower_speed * dt_);
  ref.p_WB.z() -= lower_;
  ref.p_WC.z() -= lower_;
  ref_z_ = ref.p_WB.z();
  return true;
}

std::array<bool, model::kLegs> PlanTracker::plannedStance() const {
  std::array<bool, model::kLegs> down{};
  for (int f = 0; f < model::kLegs; ++f) down[f] = plan_stance_[f] && !searching_[f];
  return down;
}

bool PlanTracker::jointTargets(const Plan& plan, double now_s, Eigen::VectorXd& q, Eigen::VectorXd& q_next) const {
  const double t = now_s - plan.t0;
  return plan.jointTargets(t, q) && plan.jointTargets(t + dt_, q_next);
}

}  // namespace pronk::planning
