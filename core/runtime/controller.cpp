#include "core/runtime/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/model/algorithms.hpp"

namespace pronk::runtime {

namespace {

// The largest gain (kp or kd) that every joint's actuator can take.
double commonCeiling(const model::Robot& robot, can::mit::Range can::mit::ActuatorRanges::*gain) {
  double c = 1e9;
  for (const model::MotorMapEntry& m : robot.config.motors)
    c = std::min(c, (can::mit::findActuator(m.model)->*gain).max);
  return c;
}

// A gain the encoder would clamp is a configuration error: the controller never asks a driver for
// more than its table can carry, so what it asks is what the joint gets.
void requireWithin(const model::Robot& robot, int k, double kp, double kd, const char* what) {
  const can::mit::ActuatorRanges& a = *can::mit::findActuator(robot.config.motors[static_cast<std::size_t>(k)].model);
  if (kp >= a.kp.min && kp <= a.kp.max && kd >= a.kd.min && kd <= a.kd.max) return;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (kp %g, kd %g) is beyond %s's actuator %s (kp %g..%g, kd %g..%g)", what, kp, kd,
                robot.model.joint_names[static_cast<std::size_t>(k)].c_str(), std::string(a.model).c_str(), a.kp.min,
                a.kp.max, a.kd.min, a.kd.max);
  throw std::invalid_argument(buf);
}

}  // namespace

ControllerOptions ControllerOptions::forRobot(const model::Robot& robot) {
  const model::RobotGains& g = robot.config.gains;
  ControllerOptions o;
  o.stand_up_time = g.stand_up_time;
  o.contact_force = g.contact_force;
  o.wbc.base_kp = g.base_kp;
  o.wbc.base_kd = g.base_kd;
  o.wbc.orientation_kp = g.orientation_kp;
  o.wbc.orientation_kd = g.orientation_kd;
  o.wbc.swing_kp = g.swing_kp;
  o.wbc.swing_kd = g.swing_kd;
  o.wbc.friction = g.friction;
  return o;
}

double Controller::standUpKp(const model::Robot& robot, const ControllerOptions& o) {
  if (o.stand_up_kp > 0) return o.stand_up_kp;
  double effort = 1e9;
  for (int k = 0; k < robot.model.nj; ++k) effort = std::min(effort, robot.config.joint_limits[k].effort);
  if (!std::isfinite(effort)) effort = 30.0;
  // A third of the weakest joint's torque per 0.1 rad, within every actuator's range.
  return std::min(effort / 3.0 / 0.1, commonCeiling(robot, &can::mit::ActuatorRanges::kp));
}

double Controller::derivedKd(const model::Robot& robot, double wanted) {
  return std::min(wanted, commonCeiling(robot, &can::mit::ActuatorRanges::kd));
}

void Controller::checkGains(const model::Robot& robot, const ControllerOptions& o) const {
  for (int k = 0; k < robot.model.nj; ++k) {
    const double effort = robot.config.joint_limits[static_cast<std::size_t>(k)].effort;
    requireWithin(robot, k, kp_up_, kd_up_, "the stand-up and hold gains");
    requireWithin(robot, k, 0.0, kd_damp_, "the damping gain");
    requireWithin(robot, k, o.locomotion.swing_joint_kp * effort, o.locomotion.swing_joint_kd * effort,
                  "the swing legs' joint gains");
    requireWithin(robot, k, o.wbc.joint_kp, o.wbc.joint_kd, "the whole-body controller's joint gains");
  }
}

Controller::Controller(const model::Robot& robot, HardwareInterface& io, const ControllerOptions& options,
                       const planning::GaitLibrary* gaits, planning::PlanSource* planner)
    : robot_(robot),
      io_(io),
      gaits_(gaits),
      dt_(1.0 / options.rate),
      kp_up_(standUpKp(robot, options)),
      kd_up_(options.stand_up_kd > 0 ? options.stand_up_kd : derivedKd(robot, kp_up_ / 40.0)),
      kd_damp_(options.damping_kd > 0 ? options.damping_kd : derivedKd(robot, kp_up_ / 10.0)),
      command_timeout_(options.command_timeout),
      torque_scale_(options.torque_scale),
      contacts_(robot, options.contact_force),
      est_(robot, options.noise),
      data_(robot.model),
      q_kin_(robot.nominalConfiguration()),
      drivers_(robot, 1.0 / options.rate),
      supervisor_(robot, options.safety, options.driver_watchdog),
      body_(robot, options.wbc, kp_up_, kd_up_),
      passive_(0.0, 0.0),
      damping_(0.0, kd_damp_),
      stand_up_(robot, options.stand_up_time, kp_up_, kd_up_),
      stand_(robot, body_),
      locomotion_(robot, options.locomotion, dt_, gaits, planner, body_) {
  checkGains(robot, options);
  if (!(options.torque_scale > 0.0 && options.torque_scale <= 1.0)) {
    throw std::invalid_argument("the torque scale must be in (0, 1]");
  }
  if (gaits != nullptr && !options.default_gait.empty()) {
    const planning::Gait* g = gaits->find(options.default_gait);
    if (g == nullptr) {
      std::string known;
      for (const planning::Gait& k : gaits->gaits) known += (known.empty() ? "" : ", ") + k.name;
      throw std::invalid_argument("default gait '" + options.default_gait + "' is not in the gait library (" + known +
                                  ")");
    }
    motion_.gait = static_cast<int>(g - gaits->gaits.data());
  }
  const int nj = robot.model.nj;
  cmd_.resize(static_cast<std::size_t>(nj));
  ein_.q_j = Eigen::VectorXd::Zero(nj);
  ein_.qd_j = Eigen::VectorXd::Zero(nj);
  q_kin_.head<3>().setZero();  // feet relative to the base position; the estimate's is added
  state_.dt = dt_;
  state_.readings = &io.readings();
  state_.estimate = &est_.estimate();
  state_.q = robot.nominalConfiguration();
  state_.u = Eigen::VectorXd::Zero(robot.model.nu);
  state_.kin = &data_;
}

bool Controller::bringUp(double timeout_s, std::string& why) {
  const std::int64_t end = can::monotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  // Enter motor mode until every driver answered once (a driver answers every frame it takes).
  std::vector<bool> seen(static_cast<std::size_t>(robot_.model.nj), false);
  while (can::monotonicNs() < end) {
    io_.sendSpecial(can::mit::Special::kEnterMotorMode);
    io_.closePeriod();
    io_.read(std::min(end, can::monotonicNs() + 200000000));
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
  passive_.update(state_, cmd_);
  io_.write(cmd_);
  return true;
}

void Controller::command(const OperatorCommand& c, double received_s) {
  op_.last_command_s = received_s;
  if (c.estop) op_.estop = true;
  if (c.mode == CommandMode::kStand) op_.stand = true;
  if (c.mode == CommandMode::kWalk) op_.walk = true;
  motion_.v_x = c.v_x;
  motion_.v_y = c.v_y;
  motion_.yaw_rate = c.yaw_rate;
  motion_.height = c.body_height;
  if (c.gait >= 0 && gaits_ != nullptr && c.gait < static_cast<int>(gaits_->gaits.size())) motion_.gait = c.gait;
  if (c.mode == CommandMode::kReset) {
    op_.reset = true;
    op_.estop = false;  // the latch itself is the safety monitor's: a reset releases the request
  }
}

void Controller::tick(double now_s, std::int64_t deadline_ns) {
  rec_ = TickRecord{};
  rec_.time = now_s;
  state_.time = now_s;
  body_.clearStatus();
  rec_.all_answered = io_.read(deadline_ns);
  estimate();
  const SupervisedMode m = supervise();
  dynamics(m.mode);
  motionDeadMan(m.mode);
  update(m);
  write(m);
  recordTick(m.mode);
}

// Contacts, the base estimate, and the feet at the estimate: the tick's RobotState.
void Controller::estimate() {
  const JointReadings& r = io_.readings();
  ein_.q_j = r.q;
  ein_.qd_j = r.qd;
  if (r.imu.status & can::imu::kValid) {
    ein_.q_WB = r.imu.q_WB;
    ein_.omega_B = r.imu.omega_B;
    ein_.f_B = r.imu.f_B;
  }
  state_.q_WB_imu = ein_.q_WB;
  // The tick's placement pass, at the base origin until the estimate says where the base is.
  q_kin_.segment<4>(3) = ein_.q_WB.coeffs();
  q_kin_.tail(robot_.model.nj) = r.q;
  model::forwardKinematics(robot_.model, data_, q_kin_);
  contacts_.update(data_, r.tau, state_.legs);
  ein_.contact = state_.legs.contact;
  ein_.kinematics = &data_;
  // Walking, a foot counts for the estimator only where the plan has it down (a swing foot's
  // torques can look like a load) and it was not sliding last tick (no still point), unless every
  // foot down slides: the slides are judged against the estimate's base velocity, and an estimate
  // left to the IMU would drift into more of them (on the patch of 0.2 the a30's did, and fell).
  if (locomotion_.walking()) {
    const std::array<bool, model::kLegs> planned = locomotion_.plannedStance();
    bool one_holds = false;
    for (int f = 0; f < model::kLegs; ++f) {
      ein_.contact[f] = ein_.contact[f] && planned[f];
      one_holds = one_holds || (ein_.contact[f] && !locomotion_.slipping(f));
    }
    for (int f = 0; f < model::kLegs && one_holds; ++f) ein_.contact[f] = ein_.contact[f] && !locomotion_.slipping(f);
  }
  if (!estimator_started_ || restart_estimate_) {
    // The base above the feet: the lowest foot on the ground (height 0); x and y at the origin
    // at start, where the estimate was held at a restart.
    double lowest = 0.0;
    for (int f = 0; f < model::kLegs; ++f) lowest = std::min(lowest, data_.p_WF[robot_.config.legs[f].foot_frame].z());
    const Eigen::Vector3d held = estimator_started_ ? est_.estimate().p_WB : Eigen::Vector3d::Zero();
    est_.reset(ein_, Eigen::Vector3d(held.x(), held.y(), -lowest + model::footCentreHeight(robot_.config)));
    estimator_started_ = true;
    restart_estimate_ = false;
  } else if (!estimate_held_) {
    est_.update(ein_, dt_);
  }
  est_.fullState(ein_, state_.q, state_.u);
  state_.stance = ein_.contact;
  model::moveBase(robot_.model, data_, state_.q.head<3>());
  for (int f = 0; f < model::kLegs; ++f) state_.p_WF[f] = data_.p_WF[robot_.config.legs[f].foot_frame];
}

// The rest of the model pass, where a mode needs it (the whole-body controller): velocities and
// dynamics at the estimate's u on the placements already there.
void Controller::dynamics(Mode mode) {
  if (mode != Mode::kStand && mode != Mode::kLocomotion) return;
  model::computeAllAtPlacements(robot_.model, data_, state_.u);
}

SupervisedMode Controller::supervise() {
  // cmd_ still holds what was sent last period: the replies of this one answer it.
  driver_health_ = drivers_.update(cmd_, io_.readings());
  const SupervisedMode m = supervisor_.step(state_.time, io_.readings(), ein_.q_WB, est_.estimate().diverged,
                                            stand_up_.done(state_.time), driver_health_, op_);
  if (m.mode != Mode::kStandUp) stand_up_.leave();
  if (m.mode != Mode::kStand && m.mode != Mode::kLocomotion) locomotion_.stop();
  if (m.entered && m.mode == Mode::kStandUp) stand_up_.enter(state_);
  // The estimate: held while in PASSIVE, started again from the legs as the stand-up begins.
  estimate_held_ = m.mode == Mode::kPassive;
  if (m.entered && m.mode == Mode::kStandUp) restart_estimate_ = true;
  // Entering STAND from below (not from a walk, which lands its swings first): hold the base.
  if (m.entered && m.mode == Mode::kStand && m.from != Mode::kLocomotion) stand_.enter(state_);
  return m;
}

void Controller::motionDeadMan(Mode mode) {
  rec_.motion_timed_out = mode == Mode::kLocomotion && state_.time - op_.last_command_s > command_timeout_;
  if (!rec_.motion_timed_out) return;
  motion_.v_x = motion_.v_y = motion_.yaw_rate = 0.0;
}

void Controller::update(const SupervisedMode& m) {
  switch (m.mode) {
    case Mode::kPassive:
      passive_.update(state_, cmd_);
      break;
    case Mode::kStandUp:
      stand_up_.update(state_, cmd_);
      break;
    case Mode::kStand:
    case Mode::kLocomotion:
      if (locomotion_.available() && (m.mode == Mode::kLocomotion || locomotion_.walking())) {
        locomotion_.update(state_, motion_, m.mode == Mode::kLocomotion, cmd_);
        rec_.plan_age = locomotion_.planAge();
      } else {
        stand_.update(state_, cmd_);
      }
      break;
    case Mode::kDamping:
    case Mode::kEStop:
      damping_.update(state_, cmd_);
      break;
  }
}

// Whether to ask every driver into motor mode this period (before its commands).
bool Controller::rearm(const SupervisedMode& m) {
  const double now = state_.time;
  const bool resting_mode = m.mode == Mode::kPassive || m.mode == Mode::kDamping || m.mode == Mode::kEStop;
  bool due = m.loop_stalled;  // the drivers went limp while the loop was away
  due = due || (m.entered && (m.mode == Mode::kStandUp || m.mode == Mode::kDamping || m.mode == Mode::kEStop));
  due = due || (resting_mode && now >= next_rearm_s_);
  due = due || (m.mode == Mode::kStandUp && driver_health_.out_of_motor_mode >= 0 && now >= next_rearm_s_);
  if (!due) return false;
  next_rearm_s_ = now + (m.mode == Mode::kStandUp ? 0.02 : 0.5);
  drivers_.clear();  // a driver just asked back gets its periods to show torque again
  return true;
}

void Controller::write(const SupervisedMode& m) {
  if (rearm(m)) io_.sendSpecial(can::mit::Special::kEnterMotorMode);
  if (torque_scale_ < 1.0 && (m.mode == Mode::kStandUp || m.mode == Mode::kStand || m.mode == Mode::kLocomotion)) {
    for (JointCommand& c : cmd_) {
      c.kp *= torque_scale_;
      c.kd *= torque_scale_;
      c.tau_ff *= torque_scale_;
    }
  }
  io_.write(cmd_);
}

void Controller::recordTick(Mode mode) {
  const JointReadings& r = io_.readings();
  rec_.mode = mode;
  rec_.wbc_status = body_.lastStatus();
  const estimation::BaseEstimate& e = est_.estimate();
  for (int k = 0; k < model::kJoints && k < robot_.model.nj; ++k) {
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
  rec_.normal_force = state_.legs.normal_force;
  rec_.planned_stance = locomotion_.plannedStance();
  for (int f = 0; f < model::kLegs; ++f) rec_.slipping[f] = locomotion_.slipping(f);
  const std::array<double, model::kLegs>& scale = locomotion_.slip().frictionScale();
  rec_.friction_scale = locomotion_.walking() ? *std::min_element(scale.begin(), scale.end()) : 1.0;
  rec_.slips = locomotion_.slip().slips();
  const wbc::WbcReference& ref = body_.reference();
  for (int i = 0; i < 3; ++i) {
    rec_.p_ref[i] = ref.p_WB[i];
    rec_.v_ref[i] = ref.v_WB[i];
  }
  rec_.command = {motion_.v_x, motion_.v_y, motion_.yaw_rate};
  rec_.gait = locomotion_.gait();
  rec_.operator_gait = motion_.gait;
  rec_.estimator_innovation = e.innovation;
}

}  // namespace pronk::runtime
