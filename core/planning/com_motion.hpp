// CoM motion optimization (docs/method.md §3): quintic segments per axis over the horizon, a
// constant-Hessian cost (acceleration, path regularizer, slacks), linear equalities (initial
// state, junction continuity, ballistic flight), and ZMP inequalities linearized at each SQP
// iterate. Three solvers behind one interface: the SQP in knot states, whose every iteration is
// one chain QP (chain_qp.hpp; the default, linear in the horizon); the same SQP on the
// coefficients with each QP dense on eiquadprog (equalities eliminated once, the reduced Hessian
// factored once per problem: the reference); and NLopt's SLSQP on the dense problem.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <array>
#include <span>

#include "core/planning/gait.hpp"
#include "core/planning/support_polygon.hpp"

namespace pronk::planning {

// One quintic segment of the problem; `flight_before` > 0 when a ballistic flight of that
// duration separates it from the previous segment (or, for the first segment, from now).
struct ComSegmentSpec {
  double duration = 0.1;
  double flight_before = 0.0;
  SupportPolygon polygon;
  bool same_support = false;  // a further piece of the previous segment's stance interval
};

// Where the CoM's acceleration is continuous, besides the position and velocity everywhere.
// Within one support polygon nothing asks the ZMP to move at once, and a jump in the acceleration
// there is a jump in the WBC's base feed-forward and in the contact forces; where the support
// changes the ZMP has to move to the new polygon, which needs the jump (kEverywhere
// forbids it). The jumps kWithinSupport removes are small (docs/method.md §3 has the figures).
enum class AccelerationContinuity { kNone, kWithinSupport, kEverywhere };

struct ComWeights {
  double acceleration = 1.0;
  double path_xy = 20.0;  // per sample, on the deviation from π
  double path_z = 200.0;
  double overshoot_lin = 10.0;  // z overshoot slack ε_z
  double overshoot_quad = 1e3;
  double soft_lin = 1e3;  // softened ZMP samples
  double soft_quad = 1e3;
};

struct ComOptions {
  int samples_per_segment = 5;
  int soft_samples = 3;  // the first samples of the horizon whose ZMP rows have a slack
  AccelerationContinuity acceleration_continuity = AccelerationContinuity::kWithinSupport;
  int max_iterations = 10;      // SQP iterations (SLSQP: 20× as many evaluations)
  double tolerance = 1e-7;      // on the step (SLSQP: on the variables), m
  double zmp_tolerance = 1e-4;  // SQP: stop when the linearized ZMP rows are this close, m of ZMP
};

struct ComProblem {
  std::vector<ComSegmentSpec> segments;
  bool ends_in_flight = false;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  // estimated CoM state, world
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  bool use_initial_acceleration = false;
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
  // Path regularizer π: from path_start at `height` above the ground, the path of the command
  // over the horizon τ: v_ref (world, horizontal) turning at yaw_rate, π(t) = path_start +
  // ∫₀ᵗ R(ω s) v_ref ds (arcDisplacement), held at its end after τ, its z `height` above the
  // ground under it. The planner starts it on the previous plan's path, near the CoM
  // (Planner::pathStart says why).
  Eigen::Vector2d path_start = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_ref = Eigen::Vector2d::Zero();
  double yaw_rate = 0.0;
  double height = 0.45;  // nominal CoM height above the ground
  // The ground, a plane: z = ground_height + ground_gradient · (xy − path_start). The ZMP rows
  // put the ZMP on it (about its normal: docs/method.md §3).
  double ground_height = 0.0;
  Eigen::Vector2d ground_gradient = Eigen::Vector2d::Zero();
  double gravity = 9.81;
  // Stability margin: polygons shrink by this much, or by a third of their inradius when that
  // is less (a line or point polygon keeps its width).
  double zmp_margin = 0.02;
  ComWeights weights;

  double horizon() const;  // segments and flights
};

// The segments of a contact schedule (docs/method.md §2): each stance interval split evenly into
// pieces no longer than max_segment, with the support polygon of its stance feet (feet[i]: the
// ground-plane position of every leg during interval i); a flight interval becomes the
// flight_before of the next segment, or ends_in_flight. A stance interval shorter than
// min_segment joins the next segment (the first interval) or the one before (any other), unless
// a flight lies between. Replaces problem.segments.
void setSegments(std::span<const ContactPhase> schedule, std::span<const std::array<Eigen::Vector2d, kLegs>> feet,
                 double max_segment, ComProblem& problem, double min_segment = 0.01);

// The solved plan in the design's parameterization: per segment x(t) = η(t)ᵀ α_axis on local
// time t ∈ [0, Δt]; flights between segments are ballistic.
struct ComPlanSegment {
  double start = 0.0;  // from the plan's start, s
  double duration = 0.0;
  Eigen::Matrix<double, 3, 6> alpha;  // rows x, y, z
};

struct ComState {
  Eigen::Vector3d p, v, a;
};

struct ComPlan {
  std::vector<ComPlanSegment> segments;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), v0 = Eigen::Vector3d::Zero();  // for a start in flight
  Eigen::Vector3d g{0, 0, -9.81};
  bool ends_in_flight = false;

  double duration() const { return segments.empty() ? 0.0 : segments.back().start + segments.back().duration; }
  // Valid for any t: before the first segment and in flights ballistic, after the end ballistic
  // (ending in flight) or at constant velocity.
  ComState at(double t) const;
};

// kSqpChain: the SQP in knot states, each QP a chain (chain_qp.hpp): linear in the horizon, the
// default. kSqpEiquadprog: the same SQP on the coefficients, equalities eliminated, each QP dense
// on eiquadprog: the reference. kSlsqpNlopt: NLopt's SLSQP on the dense problem.
enum class ComSolverKind { kSqpChain, kSqpEiquadprog, kSlsqpNlopt };
// "sqp" (chain) | "sqp-dense" | "slsqp"; throws InputError
ComSolverKind comSolverKind(const std::string& name);

struct ComSolveInfo {
  bool ok = false;
  int iterations = 0;
  double max_violation = 0.0;  // of the hard ZMP rows at the samples, in c units (≤ 0 is inside)
  double soft_used = 0.0;      // sum of the ZMP slacks
  double overshoot = 0.0;      // ε_z
  double cost = 0.0;
};

class ComMotionOptimizer {
 public:
  explicit ComMotionOptimizer(ComSolverKind kind = ComSolverKind::kSqpChain, const ComOptions& options = {});
  ~ComMotionOptimizer();
  ComMotionOptimizer(const ComMotionOptimizer&) = delete;
  ComMotionOptimizer& operator=(const ComMotionOptimizer&) = delete;

  // Solves and writes the plan; `warm` (the plan in force, shifted so its time 0 is now) is the
  // first linearization point of the ZMP rows. Never throws on an infeasible request: the slacks
  // give the nearest plan; info.ok is false only if a solver failed outright.
  ComSolveInfo solve(const ComProblem& problem, ComPlan& plan, const ComPlan* warm = nullptr, double warm_shift = 0.0);

  ComSolverKind kind() const { return kind_; }
  const ComOptions& options() const { return options_; }

  // Largest difference between the analytic gradients of the ZMP rows in the reduced variables
  // (what both solvers use) and central differences, at a point `scale` away from the
  // equality-constrained minimum in random directions (seeded). For tests; allocates.
  double zmpGradientError(const ComProblem& problem, double scale = 0.05, unsigned seed = 1);

  // The path regularizer of a problem at time t (for tests and plots).
  static Eigen::Vector3d regularizer(const ComProblem& problem, double t);

  struct Impl;

 private:
  ComSolverKind kind_;
  ComOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pronk::planning
