// The minimum-jerk blend from 0 to 1 on s ∈ [0, 1]: q(s) = 10s³ − 15s⁴ + 6s⁵, with zero first and
// second derivatives at both ends. The stand-up path and the swing feet's height ramp use it.
#pragma once

namespace pronk {

struct MinJerk {
  double q, dq, ddq;  // value and derivatives with respect to s
};

inline MinJerk minJerk(double s) {
  const double s2 = s * s;
  return {s2 * s * (10 - 15 * s + 6 * s2), 30 * s2 * (1 - s) * (1 - s), 60 * s * (1 - s) * (1 - 2 * s)};
}

}  // namespace pronk
