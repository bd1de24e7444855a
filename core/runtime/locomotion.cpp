#include "core/runtime/locomotion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"

namespace pronk::runtime {
namespace {

bool liftsFeet(const planning::Gait& g) {
  return std::any_of(g.swings.begin(), g.swings.end(), [](bool sw) { return sw; });
}

planning::TouchDownSearch touchDownSearch(const model::Robot& robot) {
  planning::TouchDownSearch s;
  s.speed = robot.config.gains.touch_down_speed;
  s.depth = robot.config.gains.touch_down_depth;
  s.max_leg_length = planning::maxLegLength(robot);
  // A leg that reaches its length before the ground takes the base down by up to half the
  // depth, at a twentieth of the search's speed (0.1 m/s on the a30): off a 14 cm step the a30
  // passed 5 times in 10 at a fifth and 9 at a twentieth (landing at a 1 cm gap; 10 at 2 cm).
  s.lower_speed = s.speed / 20;
  s.lower_max = s.depth / 2;
  return s;
}

estimation::SlipOptions slipOptions(const model::Robot& robot) {
  estimation::SlipOptions o;
  o.speed = robot.config.gains.slip_speed;
  return o;
}

}  // namespace

GaitScheduler::GaitScheduler(const planning::GaitLibrary* gaits) : gaits_(gaits) {
  stand_.name = "stand";
  if (gaits_ != nullptr && gaits_->find("stand") != nullptr) stand_ = *gaits_->find("stand");
  if (liftsFeet(stand_)) throw InputError("gait library", "the gait 'stand' must keep every foot down");
  in_.gait = &stand_;
}

void GaitScheduler::start() {
  in_ = planning::PlannerInput{};
  in_.gait = &stand_;
  in_.ground_feet.fill(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
}

const planning::Gait* GaitScheduler::operatorGait(const OperatorMotion& op) const {
  if (op.gait >= 0) return &gaits_->gaits[static_cast<std::size_t>(op.gait)];
  return in_.next != nullptr ? in_.next : in_.gait;
}

void GaitScheduler::request(const planning::Gait* want) {
  // From a gait that never lifts a foot, the new one starts at once.
  if (want != in_.gait && !liftsFeet(*in_.gait) && in_.stance_lead <= 0) {
    in_.stance_lead = planning::transitionPause(*in_.gait, *want);
    in_.gait = want;
    in_.phase = 0.0;
    in_.next = nullptr;
  } else {
    in_.next = want == in_.gait ? nullptr : want;
  }
}

bool GaitScheduler::steady() const {
  return in_.stance_lead <= 0 && in_.next == nullptr && liftsFeet(*in_.gait);
}

int GaitScheduler::libraryIndex() const {
  if (gaits_ != nullptr)
    for (std::size_t g = 0; g < gaits_->gaits.size(); ++g)
      if (&gaits_->gaits[g] == in_.gait) return static_cast<int>(g);
  return -1;
}

void CommandShaper::reset() { v_ramped_.setZero(); }

void CommandShaper::update(const Eigen::Vector3d& asked) {
  const double step = opt_.command_acceleration * dt_;
  v_ramped_ += (asked - v_ramped_).cwiseMax(-step).cwiseMin(step);
}

LocomotionMode::LocomotionMode(const model::Robot& robot, const LocomotionOptions& options, double dt,
                               const planning::GaitLibrary* gaits, planning::PlanSource* planner, BodyTracking& body)
    : robot_(robot),
      opt_(options),
      dt_(dt),
      planner_(gaits != nullptr ? planner : nullptr),
      body_(body),
      p_BC_(planning::nominalComOffset(robot)),
      scheduler_(gaits),
      shaper_(options, dt),
      tracker_(robot, p_BC_, options.load_ramp, options.plan_max_age, dt, touchDownSearch(robot),
               options.track_model_com),
      slip_(slipOptions(robot)),
      knot_q_(Eigen::VectorXd::Zero(robot.model.nj)),
      knot_q_next_(Eigen::VectorXd::Zero(robot.model.nj)) {}

std::array<bool, model::kLegs> LocomotionMode::plannedStance() const {
  return walking_ ? tracker_.plannedStance() : std::array<bool, model::kLegs>{true, true, true, true};
}

void LocomotionMode::update(const RobotState& s, const OperatorMotion& op, bool go, std::vector<JointCommand>& cmd) {
  if (!walking_) {
    walking_ = true;
    scheduler_.start();
    tracker_.reset();
    shaper_.reset();
    slip_.reset();
    next_submit_s_ = s.time;
  } else {
    scheduler_.advance(dt_);
  }
  scheduler_.request(go ? scheduler_.operatorGait(op) : &scheduler_.standGait());

  // The command: only while a gait that moves is running and the operator asks.
  const bool moving = go && scheduler_.steady();
  shaper_.update(moving ? Eigen::Vector3d(op.v_x, op.v_y, op.yaw_rate) : Eigen::Vector3d::Zero());

  const planning::Plan* p = planner_->latest();
  wbc::WbcReference& ref = body_.reference();
  plan_age_ = p != nullptr ? s.time - p->t0 : -1.0;
  // The feet as measured, for the touch-down search and the slip detector: velocities and
  // centres from the tick's model pass at the estimate, and hips.
  for (int f = 0; f < model::kLegs; ++f) {
    const int frame = robot_.config.legs[static_cast<std::size_t>(f)].foot_frame;
    sensed_.v_WF[f] = model::frameVelocity(robot_.model, *s.kin, frame).head<3>();
    sensed_.p_WF[f] = s.p_WF[f];
  }
  sensed_.p_WH = planning::hipPitchJoints(robot_, *s.kin);
  const bool tracked = tracker_.track(p, s.time, sensed_, ref);
  if (!tracked) {
    // No plan yet, or the planner has stopped delivering: hold the reference, feet where they are.
    ref.stance = {true, true, true, true};
    ref.load = {1.0, 1.0, 1.0, 1.0};
    ref.v_WB.setZero();
    ref.a_WB.setZero();
    ref.v_WC.setZero();
    ref.a_WC.setZero();
    ref.w_WB.setZero();
    tracker_.holdStance();
  }
  slip_.update(dt_, ref.terrain_normal, ref.stance, sensed_.v_WF);
  ref.friction_scale = slip_.frictionScale();
  const wbc::QpStatus status = body_.track(s, cmd);
  if (tracked && status != wbc::QpStatus::kFailed && tracker_.jointTargets(*p, s.time, knot_q_, knot_q_next_)) {
    // Swing legs: the joint PD on the plan's IK targets. A foot searching for the ground below
    // its planned foothold has none: the WBC's swing task takes it down.
    for (int f = 0; f < model::kLegs; ++f) {
      if (ref.stance[f] || tracker_.searching(f)) continue;
      for (int j : robot_.config.legs[f].joints) {
        JointCommand& jc = cmd[static_cast<std::size_t>(j)];
        const double effort = robot_.config.joint_limits[static_cast<std::size_t>(j)].effort;
        jc.q_des = knot_q_[j];
        jc.qd_des = (knot_q_next_[j] - knot_q_[j]) / dt_;
        jc.kp = opt_.swing_joint_kp * effort;
        jc.kd = opt_.swing_joint_kd * effort;
      }
    }
  }
  submit(s, op, go);
}

// The state this tick and the shaped command, to the planner, once every re-plan interval.
void LocomotionMode::submit(const RobotState& s, const OperatorMotion& op, bool go) {
  if (s.time < next_submit_s_) return;
  next_submit_s_ = std::max(next_submit_s_ + opt_.replan_period, s.time);
  planning::PlannerInput& in = scheduler_.input();
  const Eigen::Quaterniond q_WB(s.q.segment<4>(3));
  in.time = s.time;
  if (opt_.track_model_com) {
    in.p_com = s.kin->p_WCoM;
    in.v_com.noalias() = s.kin->J_CoM * s.u;
  } else {
    planning::baseFixedCom(s.q, s.u, p_BC_, in.p_com, in.v_com);
  }
  in.yaw = headingOf(q_WB);
  in.p_WH = planning::hipPitchJoints(robot_, *s.kin);
  for (int f = 0; f < model::kLegs; ++f) {
    in.feet[f] = model::contactPoint(robot_.config, s.p_WF[f]);
    // A foot down (planned and felt) marks the ground.
    if (s.stance[f] || !in.ground_feet[f].allFinite()) in.ground_feet[f] = in.feet[f];
  }
  const Eigen::Vector3d v_ref = go ? shaper_.reference() : Eigen::Vector3d::Zero();
  in.v_ref = v_ref.head<2>();
  in.yaw_rate = v_ref.z();
  in.height = op.height;  // CoM above the ground; 0 = nominal
  planner_->submit(in);
}

}  // namespace pronk::runtime
