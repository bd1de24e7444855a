#include "core/estimation/slip_detector.hpp"

#include <algorithm>

namespace pronk::estimation {

void SlipDetector::reset() {
  fast_for_.fill(0.0);
  slipping_.fill(false);
  since_slip_.fill(1e9);
  scale_.fill(1.0);
  slips_ = 0;
}

void SlipDetector::update(double dt, const Eigen::Vector3d& n_ground, const std::array<bool, model::kLegs>& stance,
                          const std::array<Eigen::Vector3d, model::kLegs>& v_WF) {
  for (int f = 0; f < model::kLegs; ++f) {
    since_slip_[f] += dt;
    if (!stance[f]) {
      fast_for_[f] = 0.0;
      slipping_[f] = false;
    } else {
      const Eigen::Vector3d v_along = v_WF[f] - n_ground.dot(v_WF[f]) * n_ground;
      fast_for_[f] = v_along.norm() > opt_.speed ? fast_for_[f] + dt : 0.0;
      const bool now = fast_for_[f] >= opt_.confirm - 0.5 * dt;  // lasted confirm, to the tick
      if (now && !slipping_[f]) ++slips_;
      slipping_[f] = now;
      if (now) since_slip_[f] = 0.0;
    }
    if (since_slip_[f] <= opt_.hold) {
      scale_[f] = opt_.friction_scale;
    } else {
      // Back to the full pyramid along a ramp from friction_scale.
      const double back = opt_.recover > 0.0 ? (since_slip_[f] - opt_.hold) / opt_.recover : 1.0;
      scale_[f] = std::min(1.0, opt_.friction_scale + (1.0 - opt_.friction_scale) * back);
    }
  }
}

}  // namespace pronk::estimation
