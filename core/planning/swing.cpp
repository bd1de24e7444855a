#include "core/planning/swing.hpp"

#include <algorithm>

#include "core/common/min_jerk.hpp"

namespace pronk::planning {

FootState swingState(const SwingSpec& sw, double t) {
  const double T = std::max(sw.t_touch - sw.t_lift, 1e-6);
  const double s = std::clamp((t - sw.t_lift) / T, 0.0, 1.0);
  // Horizontal: the quartic blend. Vertical: a minimum-jerk ramp between the end heights plus
  // the bump b(s) = 16 s²(1 − s)², 1 at s = ½ and flat to first order at both ends; at s = ½ the
  // ramp gives the mean height, so the apex sits `height` above the higher end.
  const SwingBlend x = swingBlend(s);
  const MinJerk z = minJerk(s);
  const double u = 1 - s;
  const double b = 16 * s * s * u * u, db = 32 * s * u * (u - s), ddb = 32 * (u * u - 4 * s * u + s * s);
  const Eigen::Vector3d d = sw.to - sw.from;
  const double h = std::max(sw.from.z(), sw.to.z()) + sw.height - (sw.from.z() + sw.to.z()) / 2;
  FootState f;
  f.p.head<2>() = sw.from.head<2>() + x.q * d.head<2>();
  f.v.head<2>() = x.dq / T * d.head<2>();
  f.a.head<2>() = x.ddq / (T * T) * d.head<2>();
  f.p.z() = sw.from.z() + z.q * d.z() + h * b;
  f.v.z() = (z.dq * d.z() + h * db) / T;
  f.a.z() = (z.ddq * d.z() + h * ddb) / (T * T);
  if (t <= sw.t_lift || t >= sw.t_touch) {
    f.v.setZero();
    f.a.setZero();
  }
  return f;
}

}  // namespace pronk::planning
