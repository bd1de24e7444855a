// Slip: a loaded stance foot that moves along the ground. The WBC holds a stance foot still
// (J_s u̇ = −J̇_s u), so a foot whose velocity along the ground (the estimate's base velocity
// through the leg's kinematics) stays above `speed` for `confirm` seconds is sliding: the ground
// under it gives less friction than the WBC's pyramid assumes. A slipping foot is no still point
// for the estimator (state_estimator.hpp), which the controller leaves it out of until it stops.
// The detector can also narrow that foot's pyramid in the WBC (friction_scale < 1, kept `hold`
// seconds past the foot's last slide and brought back over `recover`), so that the tangential load
// goes to the feet that hold; it does not by default. Measured (docs/method.md §7): the m9 slides
// a foot now and then on ground of 0.8, and its bound, flying trot, trot down a slope and the push
// from its left need the tangential forces a narrowed pyramid takes away. On every foot at 0.3
// for 2 s they fell; at the sliding foot alone at 0.3 for 0.3 s the flying trot fell; at 0.5
// and 0.8 for 50 ms the push passed 4 of 10 and 2 of 5 seeds (5 of 5 at 1).
//
// Every foot the WBC has down is judged, through its load ramps too: on a patch of friction 0.2
// half the slides come 15 to 25 ms after touch-down, while the foot is being loaded, and most of
// the rest as it is unloaded before lift-off (HIL slippery_trot).
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/model/robot_config.hpp"

namespace pronk::estimation {

struct SlipOptions {
  double speed = 0.2;            // m/s along the ground (the a30's; scaledGains scales it as √l)
  double confirm = 0.006;        // s the speed must last
  double friction_scale = 1.0;   // of the WBC's μ at a foot that slides: 1 leaves it (see above)
  double hold = 0.05;            // s after the foot's last slide that it stays lowered
  double recover = 0.1;          // s over which it then returns to 1
};

class SlipDetector {
 public:
  explicit SlipDetector(const SlipOptions& options = {}) : opt_(options) { reset(); }

  void reset();
  // One tick: the feet the WBC has down, their velocities (world) and the ground's normal.
  // Allocates nothing.
  void update(double dt, const Eigen::Vector3d& n_ground, const std::array<bool, model::kLegs>& stance,
              const std::array<Eigen::Vector3d, model::kLegs>& v_WF);

  bool slipping(int foot) const { return slipping_[foot]; }
  const std::array<bool, model::kLegs>& slipping() const { return slipping_; }
  // The factor on the WBC's friction coefficient at a foot now: 1 where the ground has held,
  // down to friction_scale after a slide.
  double frictionScale(int foot) const { return scale_[foot]; }
  const std::array<double, model::kLegs>& frictionScale() const { return scale_; }
  long slips() const { return slips_; }  // slides detected since reset (one per foot and stance)
  const SlipOptions& options() const { return opt_; }

 private:
  SlipOptions opt_;
  std::array<double, model::kLegs> fast_for_{};  // s the foot has been above the speed
  std::array<bool, model::kLegs> slipping_{};
  std::array<double, model::kLegs> since_slip_{};  // s since the foot last slid
  std::array<double, model::kLegs> scale_{};
  long slips_ = 0;
};

}  // namespace pronk::estimation
