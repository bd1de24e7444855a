#include "sim/motor_driver.hpp"

#include <algorithm>
#include <cmath>

namespace pronk::sim {

VirtualMotorDriver::VirtualMotorDriver(const DriverSpec& spec, const DriverModel& model) : spec_(spec), model_(model) {}

void VirtualMotorDriver::onFrame(const can::CanFrame& frame, double t) {
  if (silent_) return;
  reply_due_ = true;
  if (const auto s = can::mit::decodeSpecial(frame)) {
    switch (*s) {
      case can::mit::Special::kEnterMotorMode:
        // Only from rest: in motor mode the firmware ignores it (its state machine has no
        // transition from MOTOR_MODE on this command), so the command in force stays.
        if (!enabled_) {
          enabled_ = true;
          cmd_ = {};
          last_command_t_ = t;
        }
        break;
      case can::mit::Special::kExitMotorMode:
        enabled_ = false;
        break;
      case can::mit::Special::kSetZero:
        zero_pending_ = true;
        break;
    }
    return;
  }
  if (const auto c = can::mit::decodeCommand(frame, *spec_.ranges)) {
    cmd_ = *c;
    last_command_t_ = t;
  } else {
    ++refused_;  // not a command this driver understands; it still answers
  }
}

double VirtualMotorDriver::jointTorque(double q, double qd, double t) {
  const double r = spec_.ratio;
  if (zero_pending_) {  // set zero: the present position reads 0 from now on
    spec_.zero_offset -= spec_.direction * q + spec_.zero_offset;
    zero_pending_ = false;
  }
  const double omega = r * spec_.direction * qd;  // at the driver's output
  double tau = 0.0;                               // likewise
  // The firmware's CAN timeout zeroes the commands and stays in motor mode: the next command acts.
  const bool timed_out = t - last_command_t_ > model_.watchdog_s;
  if (enabled_ && !silent_ && timed_out && !watchdog_limp_) ++watchdog_trips_;
  watchdog_limp_ = timed_out;
  if (enabled_ && !silent_ && !timed_out) {
    const double theta = r * (spec_.direction * q + spec_.zero_offset);
    tau = cmd_.kp * (cmd_.p_des - theta) + cmd_.kd * (cmd_.v_des - omega) + cmd_.t_ff;
    const double limit = std::min(spec_.torque_limit / r, spec_.ranges->t.max);
    tau = std::clamp(tau, -limit, limit);
    // Torque–speed: full torque up to the speed limit, falling linearly to zero at no-load speed
    // (speed_margin × the limit) while motoring; braking is not limited.
    if (tau * omega > 0.0) {
      const double w_limit = r * spec_.speed_limit;
      const double w_max = w_limit * model_.speed_margin;
      const double scale = std::clamp((w_max - std::abs(omega)) / (w_max - w_limit), 0.0, 1.0);
      tau *= scale;
    }
  }
  last_motor_torque_ = tau;
  // Friction is the joint's, whole transmission included.
  const double w = spec_.direction * qd;
  const double friction = model_.coulomb_friction * std::tanh(w / 0.01) + model_.viscous_friction * w;
  return spec_.direction * (r * tau - friction);
}

void VirtualMotorDriver::powerCycle(double q) {
  rest();
  const double r = spec_.ratio;
  const double rotor_turn = 2.0 * M_PI / spec_.ranges->gearbox;  // at the driver's output
  const double theta = r * (spec_.direction * q + spec_.zero_offset);
  // The rotor's angle within its turn, nearest the zero, is all the encoder has.
  spec_.zero_offset += (std::remainder(theta, rotor_turn) - theta) / r;
}

can::CanFrame VirtualMotorDriver::reply(double q, double qd) {
  reply_due_ = false;
  can::CanFrame f;
  if (garbage_) {
    f.id = 0;
    f.len = 6;
    for (int i = 0; i < 6; ++i) f.data[i] = static_cast<std::uint8_t>(garbage_rng_());
    return f;
  }
  const double step = 2.0 * M_PI / static_cast<double>(1u << model_.encoder_bits);
  can::mit::Reply r;
  r.motor_id = static_cast<std::uint8_t>(spec_.id);
  // The encoder sits at the driver; its steps are finer at the joint by r.
  r.p = std::round(spec_.ratio * (spec_.direction * q + spec_.zero_offset) / step) * step;
  r.v = spec_.ratio * spec_.direction * qd;
  r.t = last_motor_torque_;
  can::mit::encodeReply(r, *spec_.ranges, 0, f);
  return f;
}

}  // namespace pronk::sim
