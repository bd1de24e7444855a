#include "core/runtime/controller.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "core/common/min_jerk.hpp"
#include "core/model/algorithms.hpp"

namespace pronk::runtime {
namespace {

// Heading (yaw) of an orientation: the angle of its x axis in the ground plane.
double headingOf(const Eigen::Quaterniond& q_WB) {
  const Eigen::Vector3d x = q_WB * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

bool liftsFeet(const planning::Gait& g) {
  return std::any_of(g.swings.begin(), g.swings.end(), [](bool sw) { return sw; });
}

}  // namespace

Controller::Controller(const model::Robot& robot, RobotIo& io, const ControllerOptions& options,
                       const planning::GaitLibrary* gaits, planning::PlannerThread* planner)
    : robot_(robot),
      io_(io),
      opt_(options),
      est_(robot, options.noise),
      safety_(options.safety),
      wbc_(robot, options.wbc),
      data_(robot.model),
      q_(robot.nominalConfiguration()),
      u_(Eigen::VectorXd::Zero(robot.model.nu)),
      q_stand_start_(robot.config.nominal_joints),
      J_(3, robot.model.nu),
      gaits_(gaits),
      planner_(gaits != nullptr ? planner : nullptr) {
  const int nj = robot.model.nj;
  stand_gait_.name = "stand";
  if (gaits_ != nullptr && gaits_->find("stand") != nullptr) stand_gait_ = *gaits_->find("stand");
  for (bool sw : stand_gait_.swings)
    if (sw) throw InputError("gait library", "the gait 'stand' must keep every foot down");
  if (planner_ != nullptr) p_BC_ = planner_->planner().comOffset();
  cmd_.resize(static_cast<std::size_t>(nj));
  double effort = 1e9;
  for (int k = 0; k < nj; ++k) {
    lim_min_.push_back(robot.config.joint_limits[k].q_min);
    lim_max_.push_back(robot.config.joint_limits[k].q_max);
    effort = std::min(effort, robot.config.joint_limits[k].effort);
  }
  qj_.assign(static_cast<std::size_t>(nj), 0.0);
  if (!std::isfinite(effort)) effort = 30.0;
  kp_up_ = opt_.stand_up_kp > 0 ? opt_.stand_up_kp : effort / 3.0 / 0.1;
  kd_up_ = opt_.stand_up_kd > 0 ? opt_.stand_up_kd : kp_up_ / 40.0;
  kd_damp_ = opt_.damping_kd > 0 ? opt_.damping_kd : kp_up_ / 10.0;
  knot_q_ = Eigen::VectorXd::Zero(nj);
  knot_q_next_ = Eigen::VectorXd::Zero(nj);
  ein_.q_j = Eigen::VectorXd::Zero(nj);
  ein_.qd_j = Eigen::VectorXd::Zero(nj);
  sin_.joints = nj;
  sin_.q_min = lim_min_.data();
  sin_.q_max = lim_max_.data();
  sin_.q_j = qj_.data();
  sin_.missed_replies = io.readings().missed.data();
}

bool Controller::bringUp(double timeout_s, std::string& why) {
  const std::int64_t end = can::monotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  // Enter motor mode until every driver answered once (a driver answers every frame it takes).
  std::vector<bool> seen(static_cast<std::size_t>(robot_.model.nj), false);
  while (can::monotonicNs() < end) {
    io_.sendSpecial(can::mit::Special::kEnterMotorMode);
    io_.collect(std::min(end, can::monotonicNs() + 200000000));
    for (std::size_t k = 0; k < seen.size(); ++k) seen[k] = seen[k] || io_.readings().answered[k];
    if (std::all_of(seen.begin(), seen.end(), [](bool s) { return s; })) break;
  }
  why.clear();
  for (std::size_t k = 0; k < seen.size(); ++k)
    if (!seen[k]) why += (why.empty() ? "" : ", ") + robot_.model.joint_names[k];
  if (!why.empty()) {
    why = "no answer from " + why;
    return false;
  }
  // Zero commands until the operator asks for more; the readings are the initial joint state.
  uniform(0.0, 0.0);
  io_.sendCommands(cmd_);
  return true;
}

void Controller::command(const OperatorCommand& c, double received_s) {
  last_command_s_ = received_s;
  if (c.estop) estop_ = true;
  if (c.mode == CommandMode::kStand) request_stand_ = true;
  if (c.mode == CommandMode::kWalk) request_walk_ = true;
  op_vx_ = c.v_x;
  op_vy_ = c.v_y;
  op_yaw_rate_ = c.yaw_rate;
  op_height_ = c.body_height;
  if (c.gait >= 0 && gaits_ != nullptr && c.gait < static_cast<int>(gaits_->gaits.size())) op_gait_ = c.gait;
  if (c.mode == CommandMode::kReset) {
    reset_ = true;
    estop_ = false;  // the latch itself is the safety monitor's: a reset releases the request
  }
}

void Controller::uniform(double kp, double kd) {
  for (std::size_t k = 0; k < cmd_.size(); ++k) {
    cmd_[k].q_des = io_.readings().q[static_cast<Eigen::Index>(k)];
    cmd_[k].qd_des = 0.0;
    cmd_[k].tau_ff = 0.0;
    cmd_[k].kp = kp;
    cmd_[k].kd = kd;
  }
}

// Contact from the estimated foot force: F = −(J_leg)⁻ᵀ τ_leg (gravity of the leg neglected).
void Controller::fillContacts() {
  const JointReadings& r = io_.readings();
  model::forwardKinematics(robot_.model, data_, q_);
  for (int f = 0; f < 4; ++f) {
    const model::Leg& l = robot_.config.legs[f];
    model::frameTranslationJacobian(robot_.model, data_, l.foot_frame, J_);
    Eigen::Matrix3d Jl;
    Eigen::Vector3d tau;
    for (int i = 0; i < 3; ++i) {
      Jl.col(i) = J_.col(6 + l.joints[i]);
      tau[i] = r.tau[l.joints[i]];
    }
    J_leg_[f] = Jl;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(Jl.transpose());
    const Eigen::Vector3d F = lu.isInvertible() ? Eigen::Vector3d(-lu.solve(tau)) : Eigen::Vector3d::Zero();
    rec_.normal_force[f] = F.z();
    ein_.contact[f] = F.z() > opt_.contact_force;
  }
}

void Controller::controlStandUp(double now_s) {
  if (stand_up_start_ < 0) {
    stand_up_start_ = now_s;
    q_stand_start_ = io_.readings().q;
  }
  const double s = std::clamp((now_s - stand_up_start_) / opt_.stand_up_time, 0.0, 1.0);
  const MinJerk mj = minJerk(s);
  const double b = mj.q, db = mj.dq / opt_.stand_up_time;
  for (std::size_t k = 0; k < cmd_.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double d = robot_.config.nominal_joints[i] - q_stand_start_[i];
    cmd_[k] = {q_stand_start_[i] + b * d, db * d, 0.0, kp_up_, kd_up_};
  }
  // The weight shared by the four feet, as feed-forward: τ = −J_legᵀ λ, λ = (0, 0, m g / 4) on
  // each foot, so the PD only corrects the path instead of carrying the robot.
  const Eigen::Vector3d lambda(0, 0, -robot_.model.total_mass * robot_.model.gravity_W.z() / 4);
  for (int f = 0; f < 4; ++f) {
    const model::Leg& l = robot_.config.legs[f];
    const Eigen::Vector3d tau = -J_leg_[f].transpose() * lambda;
    for (int i = 0; i < 3; ++i) cmd_[static_cast<std::size_t>(l.joints[i])].tau_ff = tau[i];
  }
}

void Controller::controlStand() {
  const wbc::WbcOutput& out = wbc_.update(q_, u_, ref_);
  rec_.wbc_status = static_cast<int>(out.status);
  if (out.status == wbc::QpStatus::kFailed) {
    // Hold the joints where they are: better than a torque from a failed solve.
    for (std::size_t k = 0; k < cmd_.size(); ++k)
      cmd_[k] = {robot_.config.nominal_joints[static_cast<Eigen::Index>(k)], 0.0, 0.0, kp_up_, kd_up_};
    return;
  }
  for (std::size_t k = 0; k < cmd_.size(); ++k) cmd_[k] = out.commands[k];
}

// The walk: the gait clock moves on, the newest plan is taken (entered where its CoM path is
// nearest the estimate, so the reference does not jump), and its CoM, heading, contacts and
// swings become the whole-body controller's reference.
void Controller::controlLocomotion(double now_s, Mode mode) {
  const double dt = 1.0 / opt_.rate;
  if (!walking_) {
    walking_ = true;
    pin_ = planning::PlannerInput{};
    pin_.gait = &stand_gait_;
    // Unknown until the first submission takes the feet where they stand.
    pin_.ground_feet.fill(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    plan_t0_ = -1.0;
    v_integral_.setZero();
    v_filtered_.setZero();
    v_ramped_.setZero();
    next_submit_s_ = now_s;
    planned_stance_ = {true, true, true, true};
    touch_down_s_.fill(-1e9);
  } else {
    planning::advanceGaitClock(pin_, dt);
  }
  // The gait asked for: the operator's in LOCOMOTION, all feet down once the walk is over.
  const planning::Gait* want = &stand_gait_;
  if (mode == Mode::kLocomotion)
    want = op_gait_ >= 0 ? &gaits_->gaits[static_cast<std::size_t>(op_gait_)] : (pin_.next ? pin_.next : pin_.gait);
  // From a gait that never lifts a foot, the new one starts at once.
  if (want != pin_.gait && !liftsFeet(*pin_.gait) && pin_.stance_lead <= 0) {
    pin_.stance_lead = planning::transitionPause(*pin_.gait, *want);
    pin_.gait = want;
    pin_.phase = 0.0;
    pin_.next = nullptr;
  } else {
    pin_.next = want == pin_.gait ? nullptr : want;
  }

  // The velocity integral: only while a gait that moves is running and the operator asks.
  {
    Eigen::Vector3d v_h;  // heading frame v_x, v_y and the yaw rate
    v_h.head<2>() = Eigen::Rotation2Dd(-headingOf(ein_.q_WB)) * est_.estimate().v_WB.head<2>();
    v_h.z() = (ein_.q_WB * est_.estimate().omega_B).z();
    v_filtered_ += std::min(1.0, dt / opt_.velocity_filter) * (v_h - v_filtered_);
    const bool moving =
        mode == Mode::kLocomotion && pin_.stance_lead <= 0 && pin_.next == nullptr && liftsFeet(*pin_.gait);
    const Eigen::Vector3d asked = moving ? Eigen::Vector3d(op_vx_, op_vy_, op_yaw_rate_) : Eigen::Vector3d::Zero();
    const double step = opt_.command_acceleration * dt;
    v_ramped_ += (asked - v_ramped_).cwiseMax(-step).cwiseMin(step);
    if (moving && (asked - v_ramped_).isZero(1e-9)) {
      const Eigen::Vector3d e = v_ramped_ - v_filtered_;
      for (int i = 0; i < 3; ++i)
        if (std::abs(e[i]) < opt_.velocity_integral_band) v_integral_[i] += opt_.velocity_integral_gain * dt * e[i];
      v_integral_ = v_integral_.cwiseMax(-opt_.velocity_integral_limit).cwiseMin(opt_.velocity_integral_limit);
    } else {
      v_integral_ *= std::max(0.0, 1.0 - dt / 0.2);  // fades when the walk stops or changes gait
    }
  }

  const planning::Plan* p = planner_->latest();
  if (p != nullptr && p->t0 != plan_t0_) {
    // A new plan: entered at the time its CoM is nearest the estimate, within a period or two.
    plan_t0_ = p->t0;
    const double t_c = now_s - p->t0;
    const Eigen::Vector3d p_com = est_.estimate().p_WB + est_.estimate().q_WB * p_BC_;
    const double t_star = planning::entryTime(p->com, p_com, Eigen::Vector3d(1, 1, 1), t_c);
    plan_shift_ = std::clamp(t_star - t_c, -2 * dt, 2 * dt);
  }
  rec_.plan_age = p != nullptr ? now_s - p->t0 : -1.0;
  if (p == nullptr || now_s - p->t0 > opt_.plan_max_age) {
    // No plan yet, or the planner has stopped delivering: hold the reference, feet where they are.
    ref_.stance = {true, true, true, true};
    ref_.load = {1.0, 1.0, 1.0, 1.0};
    ref_.v_WB.setZero();
    ref_.a_WB.setZero();
    ref_.w_WB.setZero();
    planned_stance_ = ref_.stance;
    controlStand();
    return;
  }
  const double t = now_s - p->t0;
  const planning::ComState c = p->com.at(t + plan_shift_);
  ref_.yaw = p->yaw0 + p->yaw_rate * t;
  const Eigen::Matrix3d R = p->baseOrientation(t);
  const Eigen::Vector3d w(0, 0, p->yaw_rate);
  const Eigen::Vector3d r_BC = R * p_BC_;
  ref_.p_WB = c.p - r_BC;
  ref_.v_WB = c.v - w.cross(r_BC);
  ref_.a_WB = c.a - w.cross(w.cross(r_BC));
  ref_.q_WB = Eigen::Quaterniond(R);
  ref_.w_WB = w;
  ref_.dw_WB.setZero();
  for (int f = 0; f < 4; ++f) {
    const bool st = p->inStance(f, t);
    if (st && !planned_stance_[f]) touch_down_s_[f] = now_s;
    planned_stance_[f] = st;
    ref_.stance[f] = st;
    if (st) {
      const double since = now_s - touch_down_s_[f], until = p->nextLiftOff(f, t) - t;
      ref_.load[f] = std::clamp(std::min(since, until) / opt_.load_ramp, 0.0, 1.0);
    } else {
      const planning::FootState fs = planning::swingState(p->legs[f].swing, t);
      ref_.p_foot[f] = fs.p + Eigen::Vector3d(0, 0, robot_.config.foot_radius);  // the frame is the sphere's centre
      ref_.v_foot[f] = fs.v;
      ref_.a_foot[f] = fs.a;
    }
  }
  controlStand();
  if (rec_.wbc_status == static_cast<int>(wbc::QpStatus::kFailed)) return;
  // Swing legs: the joint PD on the plan's IK targets.
  if (p->jointTargets(t, knot_q_) && p->jointTargets(t + dt, knot_q_next_)) {
    for (int f = 0; f < 4; ++f) {
      if (ref_.stance[f]) continue;
      for (int j : robot_.config.legs[f].joints) {
        wbc::JointCommand& jc = cmd_[static_cast<std::size_t>(j)];
        const double effort = robot_.config.joint_limits[static_cast<std::size_t>(j)].effort;
        jc.q_des = knot_q_[j];
        jc.qd_des = (knot_q_next_[j] - knot_q_[j]) / dt;
        jc.kp = opt_.swing_joint_kp * effort;
        jc.kd = opt_.swing_joint_kd * effort;
      }
    }
  }
}

// The state this tick (the WBC's kinematics at the estimate) and the command, to the planner.
void Controller::submitPlannerInput(double now_s, Mode mode) {
  if (now_s < next_submit_s_) return;
  next_submit_s_ = std::max(next_submit_s_ + opt_.replan_period, now_s);
  const model::Data& d = wbc_.data();
  const Eigen::Quaterniond q_WB(q_.segment<4>(3));
  pin_.time = now_s;
  pin_.p_com = q_.head<3>() + q_WB * p_BC_;
  pin_.v_com = u_.head<3>();
  pin_.yaw = headingOf(q_WB);
  for (int f = 0; f < 4; ++f) {
    pin_.feet[f] = d.p_WF[robot_.config.legs[f].foot_frame];
    pin_.feet[f].z() -= robot_.config.foot_radius;  // the contact point
    // A foot down (planned and felt) marks the ground.
    if (ein_.contact[f] || !pin_.ground_feet[f].allFinite()) pin_.ground_feet[f] = pin_.feet[f];
  }
  const bool go = mode == Mode::kLocomotion;
  const Eigen::Vector3d v_ref = go ? Eigen::Vector3d(v_ramped_ + v_integral_) : Eigen::Vector3d::Zero();
  pin_.v_ref = v_ref.head<2>();
  pin_.yaw_rate = v_ref.z();
  pin_.height = op_height_;  // CoM above the ground; 0 = nominal
  planner_->submit(pin_);
}

void Controller::tick(double now_s, std::int64_t deadline_ns) {
  rec_ = TickRecord{};
  rec_.time = now_s;
  rec_.wbc_status = -1;
  rec_.all_answered = io_.collect(deadline_ns);
  const JointReadings& r = io_.readings();
  const double dt = 1.0 / opt_.rate;

  // Estimate.
  ein_.q_j = r.q;
  ein_.qd_j = r.qd;
  if (r.imu.status & can::imu::kValid) {
    ein_.q_WB = r.imu.q_WB;
    ein_.omega_B = r.imu.omega_B;
    ein_.f_B = r.imu.f_B;
  }
  q_.segment<4>(3) = ein_.q_WB.coeffs();
  q_.tail(robot_.model.nj) = r.q;
  fillContacts();
  // Walking, a foot counts for the estimator only where the plan has it down (a swing foot's
  // torques can look like a load).
  if (walking_)
    for (int f = 0; f < 4; ++f) ein_.contact[f] = ein_.contact[f] && planned_stance_[f];
  if (!estimator_started_) {
    // The base above the feet: the lowest foot on the ground (height 0), x and y at the origin.
    double lowest = 0.0;
    for (int f = 0; f < 4; ++f) lowest = std::min(lowest, data_.p_WF[robot_.config.legs[f].foot_frame].z() - q_[2]);
    est_.reset(ein_, Eigen::Vector3d(0, 0, -lowest + robot_.config.foot_radius));
    estimator_started_ = true;
  } else {
    est_.update(ein_, dt);
  }
  est_.fullState(ein_, q_, u_);

  // Safety.
  for (std::size_t k = 0; k < qj_.size(); ++k) qj_[k] = r.q[static_cast<Eigen::Index>(k)];
  // Roll and pitch from the gravity direction in the base frame (no Euler wrap-around).
  const Eigen::Vector3d z_B = ein_.q_WB.conjugate() * Eigen::Vector3d::UnitZ();
  sin_.time = now_s;
  sin_.imu_missed = r.imu_missed;
  sin_.roll = std::atan2(z_B.y(), z_B.z());
  sin_.pitch = -std::asin(std::clamp(z_B.x(), -1.0, 1.0));
  sin_.estimator_diverged = est_.estimate().diverged && last_mode_ != Mode::kPassive;
  sin_.last_command_time = last_command_s_;
  sin_.estop = estop_;
  sin_.shutdown = shutdown_;
  sin_.loop_stalled = last_tick_s_ >= 0 && now_s - last_tick_s_ > 0.8 * opt_.driver_watchdog;
  last_tick_s_ = now_s;
  sin_.reset = reset_;
  sin_.request_stand = request_stand_;
  sin_.request_walk = request_walk_;
  sin_.stand_up_done = stand_up_start_ >= 0 && now_s - stand_up_start_ >= opt_.stand_up_time;
  const Mode mode = safety_.step(sin_);
  reset_ = request_stand_ = request_walk_ = false;
  if (mode == Mode::kEStop) estop_ = false;  // latched there now

  // Entering STAND: hold the base where the stand-up left it, level, at the nominal height.
  if (mode == Mode::kStand && last_mode_ != Mode::kStand && last_mode_ != Mode::kLocomotion) {
    ref_ = wbc::WbcReference{};
    ref_.p_WB = est_.estimate().p_WB;
    // The nominal height above the feet (their mean contact height): on a slope the ground
    // under the hind feet is not the ground under the front ones.
    double ground = 0.0;
    for (int f = 0; f < 4; ++f)
      ground += (data_.p_WF[robot_.config.legs[f].foot_frame].z() - robot_.config.foot_radius) / 4;
    ref_.p_WB.z() = ground + robot_.config.nominal_base_height;
    ref_.yaw = headingOf(ein_.q_WB);
    ref_.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(ref_.yaw, Eigen::Vector3d::UnitZ()));
  }
  if (mode != Mode::kStandUp) stand_up_start_ = -1.0;
  if (mode != Mode::kStand && mode != Mode::kLocomotion) walking_ = false;
  // Joint limits for the fault check: the config's, except that a stand-up may start from a
  // collapsed posture beyond them (inside the hardware's); it is then held to where it started.
  if (mode != last_mode_) {
    for (std::size_t k = 0; k < qj_.size(); ++k) {
      const model::JointLimits& lim = robot_.config.joint_limits[k];
      const bool up = mode == Mode::kStandUp;
      // A robot still collapsing when the stand-up starts moves on a little: 0.2 rad of room.
      lim_min_[k] = up ? std::min(lim.q_min, qj_[k] - 0.2) : lim.q_min;
      lim_max_[k] = up ? std::max(lim.q_max, qj_[k] + 0.2) : lim.q_max;
    }
  }
  switch (mode) {
    case Mode::kPassive:
      uniform(0.0, 0.0);
      break;
    case Mode::kStandUp:
      controlStandUp(now_s);
      break;
    case Mode::kStand:
    case Mode::kLocomotion:
      if (planner_ != nullptr && (mode == Mode::kLocomotion || walking_)) {
        controlLocomotion(now_s, mode);
        submitPlannerInput(now_s, mode);
      } else {
        controlStand();
      }
      break;
    case Mode::kDamping:
    case Mode::kEStop:
      uniform(0.0, kd_damp_);
      break;
  }
  // After a stall the drivers' watchdog has taken them out of motor mode: bring them back.
  if (sin_.loop_stalled) io_.sendSpecial(can::mit::Special::kEnterMotorMode);
  last_mode_ = mode;
  io_.sendCommands(cmd_);

  // The record.
  rec_.mode = mode;
  const estimation::BaseEstimate& e = est_.estimate();
  for (int k = 0; k < 12 && k < robot_.model.nj; ++k) {
    rec_.q[k] = r.q[k];
    rec_.qd[k] = r.qd[k];
    rec_.tau_measured[k] = r.tau[k];
    rec_.tau_command[k] = cmd_[static_cast<std::size_t>(k)].tau_ff;
    rec_.missed_max = std::max(rec_.missed_max, r.missed[static_cast<std::size_t>(k)]);
  }
  for (int i = 0; i < 3; ++i) {
    rec_.p_WB[i] = e.p_WB[i];
    rec_.v_WB[i] = e.v_WB[i];
    rec_.omega_B[i] = e.omega_B[i];
  }
  for (int i = 0; i < 4; ++i) rec_.q_WB[i] = e.q_WB.coeffs()[i];
  rec_.contact = ein_.contact;
  rec_.planned_stance = walking_ ? planned_stance_ : std::array<bool, 4>{true, true, true, true};
  for (int i = 0; i < 3; ++i) {
    rec_.p_ref[i] = ref_.p_WB[i];
    rec_.v_ref[i] = ref_.v_WB[i];
  }
  rec_.command = {op_vx_, op_vy_, op_yaw_rate_};
  rec_.gait = -1;  // the library's index of the gait running (the built-in all-feet-down one is not in it)
  if (walking_ && gaits_ != nullptr)
    for (std::size_t g = 0; g < gaits_->gaits.size(); ++g)
      if (&gaits_->gaits[g] == pin_.gait) rec_.gait = static_cast<int>(g);
  rec_.estimator_innovation = e.innovation;
}

}  // namespace pronk::runtime
