// A plan read at the controller's time: the whole-body controller's reference (base pose and
// motion from the CoM plan and the heading, stance feet with their load ramps, swing-foot
// targets) and the swing legs' joint targets. A plan is read at the time it was made for
// (now − t0): it starts from the state measured at t0, and its CoM, contacts, swings and joint
// knots are all timed from there, so any other entry time would put the CoM on a schedule its
// feet do not share. Allocation-free after construction.
//
// Blind, the plan's touch-down is a guess: the ground may be lower than the plane the footholds
// were put on (a step down, a hole). A foot the plan puts down is not loaded until it has landed:
// it goes on straight down from where its swing left it at TouchDownSearch::speed, a swing foot
// in the reference, and its stance and load ramp start when it stops moving down (slower than
// stall × speed, once `settle` has shown it), when its hip is `reach` of the leg's length away,
// or when it has gone `depth` below the foothold. A leg at its reach below its foothold with no
// ground under it yet takes the base down (`lower_speed`, up to `lower_max`): the hip brings the
// foot on down, held at the reach, and it has landed when the ground holds it `landed_gap` above
// where the reach would put it. The contact detector cannot tell: an unloaded
// foot on the ground shows little force, and a leg the WBC swings shows forces its own joints
// make. Loaded where the plan had it, a foot in the air lets the base fall onto it and drives
// the leg into its knee's stretch limit.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/model/robot_config.hpp"
#include "core/planning/planner.hpp"
#include "core/wbc/whole_body_controller.hpp"

namespace pronk::planning {

struct TouchDownSearch {
  double speed = 2.0;           // m/s, straight down
  double depth = 0.0;           // m below the planned foothold; 0: no search (down where planned)
  double settle = 0.008;        // s before a foot's speed says it has stopped
  double stall = 0.25;          // of speed
  double max_leg_length = 0.0;  // m (maxLegLength); 0: no reach limit
  double reach = 0.97;          // of max_leg_length, hip pitch joint to foot centre
  double lower_speed = 0.0;     // m/s of the base's reference while a foot is at its reach; 0: loaded there
  double lower_max = 0.0;       // m, the most the base goes below its plan
  double landed_gap = 0.02;     // m above its target that a foot held at its reach has landed
};

// What a tick measured of the feet, world frame.
struct FeetSensed {
  std::array<Eigen::Vector3d, model::kLegs> v_WF = model::zeroPerLeg();  // foot velocities
  std::array<Eigen::Vector3d, model::kLegs> p_WH = model::zeroPerLeg();  // hip pitch joints
  std::array<Eigen::Vector3d, model::kLegs> p_WF = model::zeroPerLeg();  // foot centres
};

class PlanTracker {
 public:
  // p_BC: the CoM in the base frame that the plan's CoM puts the base at (nominalComOffset);
  // load_ramp: s over which a foot is loaded after touch-down and unloaded before lift-off;
  // max_age: s after its start beyond which a plan is not tracked; dt: the control period;
  // track_com: the WBC tracks the plan's CoM itself (the plan made from the model's CoM), not the
  // base at p_BC from it.
  PlanTracker(const model::Robot& robot, const Eigen::Vector3d& p_BC, double load_ramp, double max_age, double dt,
              const TouchDownSearch& search = {}, bool track_com = false);

  // A walk starts: every foot down, no plan entered yet.
  void reset();
  // The reference from `plan` (the newest, or nullptr) at controller time now_s, with what the
  // tick measured of the feet. False when there is no plan fresh enough to track (ref untouched).
  bool track(const Plan* plan, double now_s, const FeetSensed& feet, wbc::WbcReference& ref);
  // The plan's joint targets for now and a period later (false if it has none).
  bool jointTargets(const Plan& plan, double now_s, Eigen::VectorXd& q, Eigen::VectorXd& q_next) const;

  // The feet down in the reference: the plan's stance feet less those still searching.
  std::array<bool, model::kLegs> plannedStance() const;
  // A foot the plan has down that has not landed yet (a swing foot in the reference).
  bool searching(int foot) const { return searching_[foot]; }
  // How far the base's reference is below its plan, for legs that reached for the ground.
  double lowered() const { return lower_; }
  // Every foot down (what a hold reference has), as if no plan were tracked.
  void holdStance();

 private:
  const model::Robot& robot_;
  Eigen::Vector3d p_BC_;
  double load_ramp_, max_age_, dt_;
  TouchDownSearch search_;
  bool track_com_;
  std::array<bool, model::kLegs> plan_stance_{};  // the plan's, last tick
  std::array<bool, model::kLegs> searching_{};
  double lower_ = 0.0, ref_z_ = 0.0, plan_t0_ = 0.0;  // the lowering; last tick's base z and plan
  std::array<double, model::kLegs> touch_down_s_{}, search_start_s_{};
  std::array<Eigen::Vector3d, model::kLegs> search_from_ = model::zeroPerLeg();  // foot centre, W
};

}  // namespace pronk::planning
