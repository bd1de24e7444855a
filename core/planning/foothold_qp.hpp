// Foothold optimization (docs/method.md §4): one QP per re-plan over the next foothold (x, y) of every
// leg. Cost: weighted squared distances to the default foothold (the hip projected on the
// ground at the gait's foothold phase of the stance, moved by the gait's stance offset), to the
// foothold the hip's reference velocity implies, to the previous solution, and to the
// inverted-pendulum stabilizer
// p_default + k (v_hip − v_ref) √(h/g), with v_hip and v_ref the hip's own (a turn moves every
// hip differently). Constraint: each foothold inside the leg's reachability
// polygon, n_p vertices on a circle of radius √(l_max² − h²) around the projected hip.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>

#include "core/model/robot_config.hpp"

namespace eiquadprog::solvers {
class EiquadprogFast;
}

namespace pronk::planning {

struct FootholdWeights {
  double default_foothold = 1.0;
  double velocity = 1.0;
  double previous = 0.5;
  double pendulum = 2.0;
};

struct FootholdLeg {
  Eigen::Vector2d hip_xy = Eigen::Vector2d::Zero();  // hip projected on the ground at touch-down: the reach's centre
  // The default foothold from hip_xy (a bound's feet land inward); the reach stays about the hip.
  Eigen::Vector2d stance_offset = Eigen::Vector2d::Zero();
  // The hip's travel from touch-down to the point of the stance where the default foothold takes
  // it (the gait's foothold_phase); the velocity reference stays half a stance of v_ref ahead of
  // the hip at touch-down.
  Eigen::Vector2d default_shift = Eigen::Vector2d::Zero();
  // The hip's commanded velocity at touch-down (the CoM's, and the turn's ω × r), and its
  // velocity as measured: that plus the CoM's velocity error, turned with the heading to then.
  // Both ground plane.
  Eigen::Vector2d v_ref = Eigen::Vector2d::Zero();
  Eigen::Vector2d hip_velocity = Eigen::Vector2d::Zero();
  double hip_height = 0.45;                 // above the ground: the reach √(l² − h²)
  double stance_duration = 0.3;             // s
  std::optional<Eigen::Vector2d> previous;  // the last plan's foothold, if any
};

struct FootholdProblem {
  std::array<FootholdLeg, model::kLegs> legs;
  double pendulum_gain = 1.0;     // k
  double pendulum_height = 0.45;  // h of the pendulum term's √(h / g)
  double max_leg_length = 0.58;  // l_max
  double gravity = 9.81;
};

// The four reference points of one leg (for tests and plots).
struct FootholdReferences {
  Eigen::Vector2d default_foothold, velocity, pendulum;
};
FootholdReferences footholdReferences(const FootholdProblem& p, int leg);

class FootholdOptimizer {
 public:
  explicit FootholdOptimizer(int polygon_vertices = 8, const FootholdWeights& weights = {});
  ~FootholdOptimizer();
  FootholdOptimizer(const FootholdOptimizer&) = delete;
  FootholdOptimizer& operator=(const FootholdOptimizer&) = delete;

  // False if the QP failed (then the footholds are the references projected into reach).
  bool solve(const FootholdProblem& problem);
  const std::array<Eigen::Vector2d, model::kLegs>& footholds() const { return footholds_; }
  // Reachability radius of a leg: √(l_max² − h²), at least 1 cm (a leg at full stretch).
  static double reachRadius(const FootholdProblem& p, int leg);
  static double reachRadius(double max_leg_length, double hip_height);
  // Inscribed-polygon margin of a point for a leg (positive inside).
  double reachMargin(const FootholdProblem& p, int leg, const Eigen::Vector2d& x) const;

 private:
  Eigen::Vector2d edgeNormal(int k) const;
  double apothem(const FootholdProblem& p, int leg) const;

  int np_;
  FootholdWeights w_;
  Eigen::MatrixXd H_, CE_, CI_;
  Eigen::VectorXd g_, ce0_, ci0_, x_;
  std::unique_ptr<eiquadprog::solvers::EiquadprogFast> qp_;
  static constexpr int kVariables = 2 * model::kLegs;  // (x, y) of every leg's foothold
  std::array<Eigen::Vector2d, model::kLegs> footholds_{};
};

}  // namespace pronk::planning
