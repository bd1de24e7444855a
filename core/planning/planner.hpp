// One re-plan (docs/method.md §2–4): the contact schedule from the gait, the next footholds by the
// foothold QP, the support polygon sequence, the CoM motion by SQP, the swing trajectories and
// joint targets for the drivers' PD layer. The Planner owns its solvers; a Plan is plain data
// that the control loop reads (planner_thread.hpp hands it over).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "core/model/data.hpp"
#include "core/model/robot_config.hpp"
#include "core/planning/com_motion.hpp"
#include "core/planning/foothold_qp.hpp"
#include "core/planning/gait.hpp"
#include "core/planning/leg_ik.hpp"
#include "core/planning/support_polygon.hpp"
#include "core/planning/swing.hpp"
#include "core/planning/terrain.hpp"

namespace pronk::planning {

struct PlannerConfig {
  double horizon_cycles = 1.0;   // horizon = this many cycles of the current gait
  double max_segment = 0.15;     // s, longest CoM spline segment
  double swing_height = 0.08;    // m
  double pendulum_gain = 2.0;    // k of the inverted-pendulum foothold term (its weight is 2 of 4.5 in the QP)
  double speed_margin = 0.8;     // v_ref is capped at this fraction of what the legs can reach
  double knot_interval = 0.025;  // s, spacing of the joint-target knots; ≤ 0: none
  double foothold_freeze = 0.6;  // fraction of a swing after which its foothold no longer moves
  ComSolverKind solver = ComSolverKind::kSqpChain;
  ComOptions com;
  ComWeights weights;
  FootholdWeights foothold_weights;
  int reach_vertices = 8;
  // l_max of the reach polygon as a fraction of the fully stretched leg: a stretched knee is
  // singular and at its joint limit, so footholds stay short of it.
  double reach_fraction = 0.9;
  double zmp_margin = 0.02;
  // The path regularizer goes on from where the previous plan's has got to by now, moved to
  // within path_memory of the CoM (0: it starts at the CoM). Started at the CoM at every re-plan,
  // it forgets the lead or lag the CoM built since the last one, and only the velocity's excess,
  // against the acceleration cost, asks the next plan to make it up: trots then settled 3-4 %
  // below their command with the base-fixed CoM and 7 % above with the model's tracked
  // (docs/method.md §3). The limit keeps a push from being walked back further than this.
  double path_memory = 0.03;  // m
  // A CoM plan this far outside its hard ZMP rows (c units), or with the CoM this far above the
  // nominal height (m), is not tracked: the solver has traded the ZMP for vertical acceleration,
  // and the plan in force is better than it.
  double max_zmp_violation = 0.1;
  double max_overshoot = 0.08;
  // The base tilts to the terrain plane through this low-pass (s). The plane changes in steps as
  // feet land, and across a step down it tilts for a cycle while some feet are below and some
  // above; the attitude should follow a slope, not that (at 0.2 s, before terrain_max_residual,
  // the robot fell off the step in one run of three).
  double terrain_filter = 1.0;
  // Feet further than this (RMS, m) from the plane through them do not stand on one plane (a
  // step, some feet up and some down): the ground is then level at the stance feet's mean height.
  double terrain_max_residual = kOnePlaneResidual;
  // These defaults with the robot config's `gains:` in place of theirs.
  static PlannerConfig forRobot(const model::Robot& robot);
};

// The state and command one re-plan starts from (world frame W, z up).
struct PlannerInput {
  double time = 0.0;  // controller clock at which this state holds, s
  Eigen::Vector3d p_com = Eigen::Vector3d::Zero(), v_com = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::array<Eigen::Vector3d, kLegs> feet = model::zeroPerLeg();  // measured foot contact points (sphere bottoms)
  // Measured hip pitch joints: each one's height above where its foot last stood sets that
  // foothold's reach (docs/method.md §4).
  std::array<Eigen::Vector3d, kLegs> p_WH = model::zeroPerLeg();
  // Where each foot last stood (its contact point then): the terrain plane goes through these.
  std::array<Eigen::Vector3d, kLegs> ground_feet = model::zeroPerLeg();
  const Gait* gait = nullptr;
  double phase = 0.0;                               // of the gait, in [0, 1)
  const Gait* next = nullptr;                       // a requested gait change, at the next cycle boundary
  double stance_lead = 0.0;                         // s of all feet down still to go before `gait` starts at `phase`
  Eigen::Vector2d v_ref = Eigen::Vector2d::Zero();  // heading frame
  double yaw_rate = 0.0;
  double height = 0.0;  // CoM above the ground; 0 = the robot's nominal
};

struct LegPlan {
  bool swings = false;  // lifts off and lands within the horizon (or is in swing now)
  SwingSpec swing;      // plan time
  Eigen::Vector3d foothold = Eigen::Vector3d::Zero();
};

struct JointKnot {
  double t = 0.0;
  Eigen::Matrix<double, model::kJoints, 1> q;
};

struct Plan {
  bool valid = false;
  double t0 = 0.0;  // controller time of plan time 0
  double solve_seconds = 0.0;
  std::vector<ContactPhase> schedule;
  std::vector<SupportPolygon> polygons;  // per schedule phase; empty in flight
  ComPlan com;
  ComSolveInfo info;
  std::array<LegPlan, kLegs> legs{};
  double yaw0 = 0.0, yaw_rate = 0.0;
  TerrainPlane terrain;  // the footholds are on it
  // The terrain's gradient through the low-pass (terrain_filter): the base is tilted to it, and
  // its normal is the ZMP rows' and the WBC's friction pyramids' and control frame's (across a
  // step the plane through the feet tilts for a cycle; the contacts do not).
  Eigen::Vector2d base_slope = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_ref_world = Eigen::Vector2d::Zero();  // after the reach cap
  Eigen::Vector2d path_start = Eigen::Vector2d::Zero();  // of its path regularizer, world
  // Each hip pitch joint above its foot's centre standing where the foot last stood, as measured
  // when the plan was made: what the footholds' reach used.
  std::array<double, kLegs> hip_heights{};
  std::vector<JointKnot> knots;

  double duration() const { return com.duration(); }
  // The base's orientation to track at plan time t: the heading, tilted to the terrain.
  Eigen::Matrix3d baseOrientation(double t) const { return baseOnSlope(base_slope, yaw0 + yaw_rate * t); }
  Eigen::Vector3d groundNormal() const { return terrainNormal(base_slope); }
  // Foot target of a leg at plan time t: in swing on its trajectory, else at rest.
  FootState foot(int leg, double t, const std::array<Eigen::Vector3d, kLegs>& measured) const;
  bool inStance(int leg, double t) const;
  // Plan time of the leg's next lift-off at or after t (infinity if it stays down).
  double nextLiftOff(int leg, double t) const;
  // Joint targets at plan time t, linear between knots (false if there are none).
  bool jointTargets(double t, Eigen::Ref<Eigen::VectorXd> q) const;
};

// The input of the robot standing still at its nominal stance (CoM and feet from the model),
// running `gait` from phase 0: where offline plans, tests and benchmarks start.
PlannerInput standingInput(const model::Robot& robot, const Gait& gait);

// Each leg's hip pitch joint (its second joint) in W, from a kinematics pass: PlannerInput::p_WH.
std::array<Eigen::Vector3d, kLegs> hipPitchJoints(const model::Robot& robot, const model::Data& data);

// The gait clock of an input moved on by dt: a transition's full stance first, then the phase;
// at the cycle's end the requested gait (if any) takes over after the transition pause.
void advanceGaitClock(PlannerInput& in, double dt);

// The input a robot that tracks `plan` perfectly gives `tau` later: state from the CoM plan,
// feet from the foot targets, hips carried with the CoM and the heading, the gait phase advanced, and at the cycle's end the requested
// gait (if any) taken over. For offline plans, tools and benchmarks.
PlannerInput advanceAlongPlan(const Plan& plan, const PlannerInput& in, double tau);

// The CoM in the base frame at the robot's nominal stance: where a plan's CoM puts the base.
Eigen::Vector3d nominalComOffset(const model::Robot& robot);

// The legs' extension, the shortest leg's: from the hip's pitch joint (the second) to the foot's
// centre with every joint at zero, where the bundled robots' legs hang straight down (only the
// vertical part counts: lateral offsets in the links do not lengthen the leg).
double maxLegLength(const model::Robot& robot);

// The CoM the plans start from at the state (q, u): the point p_BC fixed to the base, at
// p_WB + R_WB p_BC, moving at v_B + ω × R_WB p_BC (ω_WB in base axes in u): with
// LocomotionOptions::track_model_com off, in place of the model's CoM (docs/method.md §3).
void baseFixedCom(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const Eigen::Vector3d& p_BC,
                  Eigen::Vector3d& p_WC, Eigen::Vector3d& v_WC);

class Planner {
 public:
  // With the robot config's gains (PlannerConfig::forRobot).
  explicit Planner(const model::Robot& robot);
  Planner(const model::Robot& robot, const PlannerConfig& config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // Writes a new plan; `previous` (the plan in force) is the CoM warm start and keeps footholds
  // and swings that are under way. plan.valid is false if a solver failed.
  void plan(const PlannerInput& in, const Plan* previous, Plan& out);

  const PlannerConfig& config() const { return config_; }
  // The CoM in the base frame at the nominal stance: where the plan's CoM puts the base.
  const Eigen::Vector3d& comOffset() const { return p_BC_nominal_; }

 private:
  // What one stage hands the next.
  struct Horizon {
    double length = 0.0;     // s
    double lead = 0.0;       // s of a transition's full stance first
    double cycle_end = 0.0;  // s: the running gait's cycle ends (a pending gait starts after)
  };
  struct MotionCommand {
    Eigen::Vector2d v_ref = Eigen::Vector2d::Zero();  // heading frame, within the legs' reach
    double yaw_rate = 0.0;                            // zero for a gait that never lifts a foot
    double height = 0.0;                              // CoM above the ground
    double yaw0 = 0.0;
    Eigen::Vector2d p_com = Eigen::Vector2d::Zero();
    Eigen::Vector2d comAt(double t) const;  // predicted at the command
  };
  struct LegTimes {
    std::array<double, kLegs> lift{}, touch{};  // plan time
    std::array<int, kLegs> touch_phase{};       // schedule phase the leg lands in, −1 after the horizon
  };
  using PhaseFeet = std::array<Eigen::Vector2d, kLegs>;

  bool acceptsInput(const PlannerInput& in) const;
  // The gait in force at plan time t: a pending one once the running cycle is done.
  static const Gait& gaitAt(const PlannerInput& in, const Horizon& h, double t);
  Horizon contactStage(const PlannerInput& in, Plan& out) const;
  double groundStage(const PlannerInput& in, const Plan* previous, Plan& out) const;
  MotionCommand commandStage(const PlannerInput& in, const FootholdProblem& fp, Plan& out) const;
  LegTimes footholdStage(const PlannerInput& in, const Plan* previous, const Horizon& h, const MotionCommand& c,
                         FootholdProblem& fp, Plan& out);
  void swingStage(const PlannerInput& in, const Plan* previous, const Horizon& h, const LegTimes& lt, Plan& out) const;
  void supportStage(const PlannerInput& in, const MotionCommand& c, const LegTimes& lt, const FootholdProblem& fp,
                    Plan& out, std::vector<PhaseFeet>& feet) const;
  Eigen::Vector2d pathStart(const PlannerInput& in, const Plan* previous) const;
  bool comStage(const PlannerInput& in, const Plan* previous, const MotionCommand& c, double ground,
                const std::vector<PhaseFeet>& feet, Plan& out);
  void jointTargetStage(const PlannerInput& in, Plan& out);
  FootholdProblem footholdProblem(const PlannerInput& in, Plan& out) const;
  Eigen::Vector2d hipAt(const MotionCommand& c, int leg, double t) const;
  Eigen::Vector2d hipVelocityAt(const MotionCommand& c, int leg, double t) const;

  const model::Robot& robot_;
  PlannerConfig config_;
  std::array<Eigen::Vector3d, kLegs> p_BN_{};  // base frame: x, y of the nominal foot, z of the hip pitch joint
  Eigen::Vector3d p_BC_nominal_ = Eigen::Vector3d::Zero();  // CoM in the base frame, nominal stance
  std::array<Eigen::Vector2d, kLegs> p_CN_{};               // base frame: x, y of the nominal foot from the CoM
  double nominal_height_ = 0.45;                            // of the CoM above the feet
  double max_leg_length_ = 0.6;
  double hip_height_ = 0.45;   // hip pitch joint above the foot's centre, nominal stance
  double reach_length_ = 0.5;  // reach_fraction × max_leg_length_
  ComMotionOptimizer com_;
  FootholdOptimizer footholds_;
  LegIk ik_;
  std::vector<PhaseFeet> phase_feet_;  // the feet of each schedule phase, reused across plans
};

}  // namespace pronk::planning
