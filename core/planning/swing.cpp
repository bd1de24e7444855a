#include "core/planning/swing.hpp"

#include <algorithm>

#include "core/common/min_jerk.hpp"

namespace pronk::planning {

FootState swingState(const SwingSpec& sw, double t) {
  const double T = std::max(sw.t_touch - sw.t_lift, 1e-6);
  const double s = std::clamp((t - sw.t_lift) / T, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  const auto [q, dq, ddq] = minJerk(s);
  // Bump b(s) = 64 s³(1 − s)³: 1 at s = ½, flat to second order at both ends.
  const double u = 1 - s;
  const double b = 64 * s3 * u * u * u, db = 192 * s2 * u * u * (u - s), ddb = 384 * s * u * (u * u - 3 * s * u + s2);
  const Eigen::Vector3d d = sw.to - sw.from;
  const double h = std::max(sw.from.z(), sw.to.z()) + sw.height - (sw.from.z() + sw.to.z()) / 2;
  // The bump's apex sits `height` above the higher end: at s = ½ the blend gives the mean height.
  FootState f;
  f.p = sw.from + q * d;
  f.v = dq / T * d;
  f.a = ddq / (T * T) * d;
  f.p.z() += h * b;
  f.v.z() += h * db / T;
  f.a.z() += h * ddb / (T * T);
  if (t <= sw.t_lift || t >= sw.t_touch) {
    f.v.setZero();
    f.a.setZero();
  }
  return f;
}

}  // namespace pronk::planning
