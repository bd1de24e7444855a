// A plan read at the controller's time: the whole-body controller's reference (base pose and
// motion from the CoM plan and the heading, stance feet with their load ramps, swing-foot
// targets) and the swing legs' joint targets. A plan is read at the time it was made for
// (now − t0): it starts from the state measured at t0, and its CoM, contacts, swings and joint
// knots are all timed from there, so any other entry time would put the CoM on a schedule its
// feet do not share. Allocation-free after construction.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/model/robot_config.hpp"
#include "core/planning/planner.hpp"
#include "core/wbc/whole_body_controller.hpp"

namespace pronk::planning {

class PlanTracker {
 public:
  // p_BC: the CoM in the base frame that the plan's CoM puts the base at (nominalComOffset);
  // load_ramp: s over which a foot is loaded after touch-down and unloaded before lift-off;
  // max_age: s after its start beyond which a plan is not tracked; dt: the control period.
  PlanTracker(const model::Robot& robot, const Eigen::Vector3d& p_BC, double load_ramp, double max_age, double dt);

  // A walk starts: every foot down, no plan entered yet.
  void reset();
  // The reference from `plan` (the newest, or nullptr) at controller time now_s. False when there
  // is no plan fresh enough to track (ref untouched).
  bool track(const Plan* plan, double now_s, wbc::WbcReference& ref);
  // The plan's joint targets for now and a period later (false if it has none).
  bool jointTargets(const Plan& plan, double now_s, Eigen::VectorXd& q, Eigen::VectorXd& q_next) const;

  const std::array<bool, model::kLegs>& plannedStance() const { return planned_stance_; }
  // Every foot down (what a hold reference has), as if no plan were tracked.
  void holdStance() { planned_stance_ = {true, true, true, true}; }

 private:
  const model::Robot& robot_;
  Eigen::Vector3d p_BC_;
  double load_ramp_, max_age_, dt_;
  std::array<bool, model::kLegs> planned_stance_{};
  std::array<double, model::kLegs> touch_down_s_{};
};

}  // namespace pronk::planning
