#include "core/bringup/jog.hpp"

#include <algorithm>

namespace pronk::bringup {

JogResult jog(const model::Robot& robot, Session& s, Operator& op, int joint, const JogOptions& o,
              const std::function<void(double, double)>& show) {
  JogResult r;
  Pacer pace(s, o.rate_hz);
  for (int i = 0; i < static_cast<int>(0.5 * o.rate_hz) && !r.answered; ++i) {
    s.probe();
    pace.wait();
    r.answered = s.readings()[joint].fresh;
  }
  if (!r.answered) return r;
  const auto& lim = robot.config.joint_limits[joint];
  r.q_start = s.readings()[joint].q;
  // A joint read outside its limits is not moved further out; it is held where it reads.
  r.target = r.q_start;
  const double band = o.torque_cap / o.kp;
  const int nj = robot.model.nj;
  // The others get no gains: a driver out of motor mode ignores a command, one in it (a stray)
  // then holds no torque.
  std::vector<JointCommand> c(static_cast<std::size_t>(nj));
  c[joint].kp = o.kp;
  c[joint].kd = o.kd;
  bool engaged = false;
  std::int64_t last_key = pace.now();
  for (int i = 0;; ++i) {
    op.update(pace.now());
    if (op.estop()) {
      r.stopped = true;
      break;
    }
    if (op.held(pace.now())) {
      last_key = pace.now();
      if (!engaged) {
        s.special(joint, can::mit::Special::kEnterMotorMode);
        engaged = true;
      }
      const double step = op.way() * o.speed / o.rate_hz;
      const double lo = std::min(lim.q_min, r.target), hi = std::max(lim.q_max, r.target);
      r.target = std::clamp(r.target + step, lo, hi);
    } else if (pace.now() - last_key > static_cast<std::int64_t>(o.idle_s * 1e9)) {
      break;
    }
    if (engaged) {
      const double q = s.readings()[joint].q;
      c[joint].q_des = std::clamp(r.target, q - band, q + band);
      s.command(c);
    } else {
      s.probe();
    }
    pace.wait();
    if (show && i % static_cast<int>(o.rate_hz / 10) == 0) show(s.readings()[joint].q, r.target);
  }
  s.allOutOfMotorMode();
  s.probe();
  pace.wait();
  r.q_end = s.readings()[joint].q;
  return r;
}

}  // namespace pronk::bringup
