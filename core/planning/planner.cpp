#include "core/planning/planner.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"
#include "core/planning/turning.hpp"

namespace pronk::planning {
namespace {

double wrap01(double x) {
  return x - std::floor(x);
}

}  // namespace

FootState Plan::foot(int leg, double t, const std::array<Eigen::Vector3d, kLegs>& measured) const {
  if (legs[leg].swings) return swingState(legs[leg].swing, t);
  return {measured[leg], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

bool Plan::inStance(int leg, double t) const {
  if (schedule.empty()) return true;
  for (const ContactPhase& p : schedule)
    if (t < p.end) return p.stance[leg];
  return schedule.back().stance[leg];
}

double Plan::nextLiftOff(int leg, double t) const {
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    if (schedule[i].end <= t) continue;
    if (!schedule[i].stance[leg]) return std::max(t, schedule[i].start);
  }
  return std::numeric_limits<double>::infinity();
}

bool Plan::jointTargets(double t, Eigen::Ref<Eigen::VectorXd> q) const {
  if (knots.empty() || q.size() != model::kJoints) return false;
  if (t <= knots.front().t) {
    q = knots.front().q;
    return true;
  }
  for (std::size_t k = 1; k < knots.size(); ++k) {
    if (t <= knots[k].t) {
      const double w = (t - knots[k - 1].t) / (knots[k].t - knots[k - 1].t);
      q = (1 - w) * knots[k - 1].q + w * knots[k].q;
      return true;
    }
  }
  q = knots.back().q;
  return true;
}

PlannerInput standingInput(const model::Robot& robot, const Gait& gait) {
  model::Data data(robot.model);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  model::forwardKinematics(robot.model, data, q);
  PlannerInput in;
  in.gait = &gait;
  in.p_com = model::centerOfMass(robot.model, data, q);
  for (int leg = 0; leg < kLegs; ++leg)
    in.feet[leg] = model::contactPoint(robot.config, data.p_WF[robot.config.legs[leg].foot_frame]);
  in.ground_feet = in.feet;
  in.p_WH = hipPitchJoints(robot, data);
  return in;
}

std::array<Eigen::Vector3d, kLegs> hipPitchJoints(const model::Robot& robot, const model::Data& data) {
  std::array<Eigen::Vector3d, kLegs> p_WH;
  for (int leg = 0; leg < kLegs; ++leg)
    p_WH[leg] = data.p_WA + data.p_AB[robot.model.joint_body[robot.config.legs[leg].joints[1]]];
  return p_WH;
}

void advanceGaitClock(PlannerInput& in, double dt) {
  if (in.gait == nullptr) return;
  if (in.stance_lead > 0) {  // a transition's full stance runs first
    const double used = std::min(dt, in.stance_lead);
    in.stance_lead -= used;
    dt -= used;
  }
  in.phase += dt / in.gait->cycle;
  if (in.phase < 1.0) return;
  in.phase -= 1.0;
  if (in.next == nullptr) return;
  // The cycle is done: all feet down for the pause, then the new gait from phase 0.
  const double over = in.phase * in.gait->cycle;
  in.stance_lead = transitionPause(*in.gait, *in.next) - over;
  in.gait = in.next;
  in.next = nullptr;
  in.phase = 0.0;
  if (in.stance_lead < 0) {
    in.phase = -in.stance_lead / in.gait->cycle;
    in.stance_lead = 0.0;
  }
}

PlannerInput advanceAlongPlan(const Plan& plan, const PlannerInput& in, double tau) {
  PlannerInput next = in;
  next.time = in.time + tau;
  const ComState s = plan.com.at(tau);
  next.p_com = s.p;
  next.v_com = s.v;
  next.yaw = plan.yaw0 + plan.yaw_rate * tau;
  const Eigen::Matrix3d R_turn(Eigen::AngleAxisd(next.yaw - in.yaw, Eigen::Vector3d::UnitZ()));
  for (int leg = 0; leg < kLegs; ++leg) {
    next.p_WH[leg] = next.p_com + R_turn * (in.p_WH[leg] - in.p_com);
    next.feet[leg] = plan.foot(leg, tau, in.feet).p;
    if (plan.inStance(leg, tau)) next.ground_feet[leg] = next.feet[leg];
  }
  advanceGaitClock(next, tau);
  return next;
}

Eigen::Vector3d nominalComOffset(const model::Robot& robot) {
  model::Data data(robot.model);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  return model::centerOfMass(robot.model, data, q) - q.head<3>();
}

double maxLegLength(const model::Robot& robot) {
  const model::Model& m = robot.model;
  model::Data zero(m);
  Eigen::VectorXd q0 = robot.nominalConfiguration();
  const Eigen::Vector3d p_WB = q0.head<3>();
  q0.tail(m.nj).setZero();
  model::forwardKinematics(m, zero, q0);
  double shortest = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const model::Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
    const double len = zero.p_AB[m.joint_body[l.joints[1]]].z() - (zero.p_WF[l.foot_frame].z() - p_WB.z());
    shortest = leg == 0 ? len : std::min(shortest, len);
  }
  return shortest;
}

void baseFixedCom(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const Eigen::Vector3d& p_BC,
                  Eigen::Vector3d& p_WC, Eigen::Vector3d& v_WC) {
  const Eigen::Quaterniond q_WB(q.segment<4>(3));
  const Eigen::Vector3d r_BC = q_WB * p_BC;
  p_WC = q.head<3>() + r_BC;
  v_WC = u.head<3>() + (q_WB * u.segment<3>(3)).cross(r_BC);
}

PlannerConfig PlannerConfig::forRobot(const model::Robot& robot) {
  PlannerConfig c;
  c.swing_height = robot.config.gains.swing_height;
  return c;
}

Planner::Planner(const model::Robot& robot) : Planner(robot, PlannerConfig::forRobot(robot)) {}

Planner::Planner(const model::Robot& robot, const PlannerConfig& config)
    : robot_(robot),
      config_(config),
      com_(config.solver, config.com),
      footholds_(config.reach_vertices, config.foothold_weights),
      ik_(robot) {
  if (robot.model.nj != model::kJoints || robot.config.legs.size() != kLegs)
    throw InputError(robot.config.config_path, "the planner needs 4 legs of 3 joints");
  // Nominal geometry from the model: hips (first joint of each leg), CoM, leg length.
  const model::Model& m = robot.model;
  model::Data data(m);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  model::forwardKinematics(m, data, q);
  const Eigen::Vector3d p_WB = q.head<3>();
  p_BC_nominal_ = nominalComOffset(robot);
  double foot_z = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const model::Leg& l = robot.config.legs[leg];
    // The leg's "hip" for footholds: the nominal foot, under the hip's pitch joint (lateral
    // offsets in the links included), so the default foothold is where the leg stands.
    p_BN_[leg] = data.p_WF[l.foot_frame] - p_WB;
    p_BN_[leg].z() = data.p_AB[m.joint_body[l.joints[1]]].z();
    p_CN_[leg] = p_BN_[leg].head<2>() - p_BC_nominal_.head<2>();
    foot_z += data.p_WF[l.foot_frame].z() / kLegs;
  }
  max_leg_length_ = maxLegLength(robot);
  // The hip pitch joint above the foot's centre at the nominal stance, and the reach and height
  // limits that follow from it (the legs stretch to reach_fraction of their length).
  hip_height_ =
      std::max(0.05, robot.config.nominal_base_height + data.p_AB[m.joint_body[robot.config.legs[0].joints[1]]].z() -
                         model::footCentreHeight(robot.config));
  reach_length_ = config.reach_fraction * max_leg_length_;
  nominal_height_ = p_WB.z() + p_BC_nominal_.z() - foot_z + model::footCentreHeight(robot.config);
}

Planner::~Planner() = default;

// The stages of one re-plan, in order. Each reads the input, what the stages before it wrote into
// the plan, and its own small struct from the stage before.

bool Planner::acceptsInput(const PlannerInput& in) const {
  if (in.gait == nullptr || !in.p_com.allFinite() || !in.v_com.allFinite() || !in.v_ref.allFinite() ||
      !std::isfinite(in.yaw) || !std::isfinite(in.yaw_rate) || !std::isfinite(in.phase) ||
      !std::isfinite(in.stance_lead))
    return false;
  for (int leg = 0; leg < kLegs; ++leg)
    if (!in.feet[leg].allFinite() || !in.ground_feet[leg].allFinite() || !in.p_WH[leg].allFinite()) return false;
  return true;
}

const Gait& Planner::gaitAt(const PlannerInput& in, const Horizon& h, double t) {
  return in.next != nullptr && t >= h.cycle_end - 1e-9 ? *in.next : *in.gait;
}

// A transition's remaining full stance, then the gait, over the horizon.
Planner::Horizon Planner::contactStage(const PlannerInput& in, Plan& out) const {
  const Gait& gait = *in.gait;
  Horizon h;
  h.length = config_.horizon_cycles * gait.cycle;
  h.lead = std::clamp(in.stance_lead, 0.0, h.length);
  h.cycle_end = h.lead + (1.0 - wrap01(in.phase)) * gait.cycle;
  out.schedule.clear();
  if (h.lead > 1e-9) out.schedule.push_back({0.0, h.lead, ContactState{true, true, true, true}});
  if (h.length - h.lead > 1e-9) {
    for (ContactPhase p : contactSchedule(gait, in.phase, h.length - h.lead, in.next)) {
      p.start += h.lead;
      p.end += h.lead;
      if (!out.schedule.empty() && out.schedule.back().stance == p.stance) {
        out.schedule.back().end = p.end;
      } else {
        out.schedule.push_back(p);
      }
    }
  }
  return h;
}

// Ground: the plane through where the feet last stood, or, when they lie on no one plane (a
// step), level at the stance feet's mean height; the base tilts to it through a low-pass.
// Returns the ground's height under the CoM.
double Planner::groundStage(const PlannerInput& in, const Plan* previous, Plan& out) const {
  out.terrain = fitTerrain(in.ground_feet);
  if (out.terrain.residual > config_.terrain_max_residual) {
    double z = 0.0;
    int n = 0;
    for (int leg = 0; leg < kLegs; ++leg)
      if (out.schedule.front().stance[leg]) z += in.feet[leg].z(), ++n;
    out.terrain.height = n > 0 ? z / n : out.terrain.height;
    out.terrain.gradient.setZero();
  }
  out.base_slope = out.terrain.gradient;
  if (previous != nullptr && previous->valid) {
    const double a = std::clamp((in.time - previous->t0) / std::max(config_.terrain_filter, 1e-6), 0.0, 1.0);
    out.base_slope = previous->base_slope + a * (out.terrain.gradient - previous->base_slope);
  }
  return out.terrain.heightAt(in.p_com.head<2>());
}

// The command within what the legs reach (the velocity foothold lands half a stance ahead), and
// the CoM height asked for, within the legs' reach and above half the nominal height.
Planner::MotionCommand Planner::commandStage(const PlannerInput& in, const FootholdProblem& fp, Plan& out) const {
  const Gait& gait = *in.gait;
  MotionCommand c;
  c.height = in.height > 0 ? std::clamp(in.height, 0.5 * nominal_height_,
                                        nominal_height_ + std::max(0.0, reach_length_ - hip_height_))
                           : nominal_height_;
  double v_max = 0.0;
  bool any_swing = false;
  // The cap from the hips' mean height: a bound's pitch raises one pair as it lowers the other,
  // and near the stretched leg the reach changes 2.3 cm per cm of height; the highest hip capped
  // the a30's speed off the 10 cm step from plan to plan (0.124 m/s RMS against 0.069 m/s).
  double h_mean = 0.0;
  for (const FootholdLeg& l : fp.legs) h_mean += l.hip_height / kLegs;
  const double reach = FootholdOptimizer::reachRadius(fp.max_leg_length, h_mean);
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!gait.swings[leg]) continue;
    const double stance = (1.0 - wrap01(gait.touch_down[leg] - gait.lift_off[leg])) * gait.cycle;
    const double v = 2 * reach / std::max(stance, 1e-3);
    v_max = any_swing ? std::min(v_max, v) : v;
    any_swing = true;
  }
  c.v_ref = in.v_ref;
  if (c.v_ref.norm() > config_.speed_margin * v_max) c.v_ref *= config_.speed_margin * v_max / c.v_ref.norm();
  c.yaw_rate = any_swing ? in.yaw_rate : 0.0;
  c.yaw0 = in.yaw;
  c.p_com = in.p_com.head<2>();
  out.v_ref_world = Eigen::Rotation2Dd(in.yaw) * c.v_ref;
  out.yaw_rate = c.yaw_rate;
  return c;
}

// Each foothold's reach from its hip's measured height above the ground under it, which without
// a map is where that leg's foot last stood: crouched, a foot reaches further. (Not the terrain
// plane: across a step it is level at the stance feet's mean height, 5 cm below the legs still on
// top, whose hips would then sit beyond their reach.)
FootholdProblem Planner::footholdProblem(const PlannerInput& in, Plan& out) const {
  FootholdProblem fp;
  fp.max_leg_length = reach_length_;
  fp.pendulum_gain = config_.pendulum_gain;
  // The pendulum's time constant stays at the nominal hip: with the measured one the a30's bound
  // tracked its velocity at 0.147 m/s RMS instead of 0.083 (pendulum_gain is tuned there).
  fp.pendulum_height = hip_height_;
  const double foot_centre = model::footCentreHeight(robot_.config);
  for (int leg = 0; leg < kLegs; ++leg) {
    // Never below 5 cm: a hip that low is a robot lying down.
    out.hip_heights[leg] = std::max(0.05, in.p_WH[leg].z() - in.ground_feet[leg].z() - foot_centre);
    fp.legs[leg].hip_height = out.hip_heights[leg];
  }
  return fp;
}

// The CoM predicted at the commanded velocity, and a hip on it, for the hips at touch-down.
Eigen::Vector2d Planner::MotionCommand::comAt(double t) const {
  return p_com + Eigen::Rotation2Dd(yaw0) * arcDisplacement(v_ref, yaw_rate, t);
}

Eigen::Vector2d Planner::hipAt(const MotionCommand& c, int leg, double t) const {
  return c.comAt(t) + Eigen::Rotation2Dd(c.yaw0 + c.yaw_rate * t) * p_CN_[leg];
}

// d/dt hipAt: R(ψ₀ + ωt) (v_ref + ω × p_CN).
Eigen::Vector2d Planner::hipVelocityAt(const MotionCommand& c, int leg, double t) const {
  const Eigen::Vector2d& p = p_CN_[leg];
  return Eigen::Rotation2Dd(c.yaw0 + c.yaw_rate * t) * (c.v_ref + c.yaw_rate * Eigen::Vector2d(-p.y(), p.x()));
}

// Per leg: lift-off and touch-down in the horizon, and the next footholds from the QP.
Planner::LegTimes Planner::footholdStage(const PlannerInput& in, const Plan* previous, const Horizon& h,
                                         const MotionCommand& c, FootholdProblem& fp, Plan& out) {
  const Gait& gait = *in.gait;
  LegTimes lt;
  for (int leg = 0; leg < kLegs; ++leg) {
    LegPlan& lp = out.legs[leg];
    lp = LegPlan{};
    lt.touch_phase[leg] = -1;
    std::size_t i = 0;
    while (i < out.schedule.size() && out.schedule[i].stance[leg]) ++i;
    if (i == out.schedule.size()) continue;  // in stance over the whole horizon
    lp.swings = true;
    lt.lift[leg] = out.schedule[i].start;
    std::size_t j = i;
    while (j < out.schedule.size() && !out.schedule[j].stance[leg]) ++j;
    if (j < out.schedule.size()) {
      lt.touch[leg] = out.schedule[j].start;
      lt.touch_phase[leg] = static_cast<int>(j);
    } else {  // lands after the horizon: when the gait says
      const double ph_end = in.phase + (h.length - h.lead) / gait.cycle;
      lt.touch[leg] = h.length + wrap01(gait.touch_down[leg] - ph_end) * gait.cycle;
    }
    FootholdLeg& fl = fp.legs[leg];
    fl.hip_xy = hipAt(c, leg, lt.touch[leg]);
    fl.stance_duration = (1.0 - wrap01(gait.touch_down[leg] - gait.lift_off[leg])) * gait.cycle;
    const Gait& lands_in = gaitAt(in, h, lt.touch[leg]);
    fl.default_shift = hipAt(c, leg, lt.touch[leg] + lands_in.foothold_phase * fl.stance_duration) - fl.hip_xy;
    fl.stance_offset = Eigen::Rotation2Dd(in.yaw + c.yaw_rate * lt.touch[leg]) *
                       Eigen::Vector2d((lands_in.stance_length - 1.0) * p_CN_[leg].x(), 0.0);
    // The hip's own velocities: the CoM's and the turn's ω × r about it, commanded at touch-down,
    // and measured, turned with the commanded heading to then (the error stays the same in the
    // heading frame). The measured hip moves with the CoM's velocity and the commanded turn: the
    // pendulum term answers the CoM's velocity error, not a yaw rate's wobble.
    fl.v_ref = hipVelocityAt(c, leg, lt.touch[leg]);
    fl.hip_velocity =
        fl.v_ref + Eigen::Rotation2Dd(c.yaw_rate * lt.touch[leg]) * (in.v_com.head<2>() - out.v_ref_world);
    if (previous != nullptr && previous->valid && previous->legs[leg].swings &&
        std::abs(previous->t0 + previous->legs[leg].swing.t_touch - (in.time + lt.touch[leg])) < 0.05)
      fl.previous = previous->legs[leg].foothold.head<2>();
  }
  for (int leg = 0; leg < kLegs; ++leg)
    if (!out.legs[leg].swings) fp.legs[leg].hip_xy = in.feet[leg].head<2>();
  footholds_.solve(fp);
  return lt;
}

// Swing trajectories to the footholds; a swing under way keeps where and when it started.
void Planner::swingStage(const PlannerInput& in, const Plan* previous, const Horizon& h, const LegTimes& lt,
                         Plan& out) const {
  // Footholds land on the ground plane, but not below the lowest foot continued along the base's
  // slope (the plane low-passed). Straddling a step the plane tilts across it at once and runs on
  // down ahead of the low feet: a foothold there lies under the ground, and the swing drives the
  // foot into it and throws the base up (docs/method.md §5). On a slope the base has tilted to the
  // plane and the footholds stay on it. One put too high only lands later: the touch-down search
  // takes it on down.
  int lowest = 0;
  for (int leg = 1; leg < kLegs; ++leg)
    if (in.ground_feet[leg].z() < in.ground_feet[lowest].z()) lowest = leg;
  const Eigen::Vector3d& p_WL = in.ground_feet[lowest];
  const TerrainPlane floor_plane{p_WL.head<2>(), p_WL.z(), out.base_slope};
  for (int leg = 0; leg < kLegs; ++leg) {
    LegPlan& lp = out.legs[leg];
    if (!lp.swings) continue;
    const Eigen::Vector2d xy = footholds_.footholds()[leg];
    lp.foothold = Eigen::Vector3d(xy.x(), xy.y(), std::max(out.terrain.heightAt(xy), floor_plane.heightAt(xy)));
    lp.swing.to = lp.foothold;
    lp.swing.t_touch = lt.touch[leg];
    lp.swing.height = gaitAt(in, h, lt.lift[leg]).swing_height * config_.swing_height;  // the gait it lifts off in
    // A swing under way keeps where and when it started, so the foot target does not jump.
    const bool under_way = lt.lift[leg] <= 0.0 && previous != nullptr && previous->valid &&
                           previous->legs[leg].swings && previous->t0 + previous->legs[leg].swing.t_lift <= in.time;
    if (under_way) {
      const SwingSpec& was = previous->legs[leg].swing;
      lp.swing.t_lift = previous->t0 + was.t_lift - in.time;
      lp.swing.t_touch = previous->t0 + was.t_touch - in.time;
      lp.swing.height = was.height;
      const double s = std::clamp(-lp.swing.t_lift / std::max(lp.swing.t_touch - lp.swing.t_lift, 1e-6), 0.0, 1.0);
      if (s > config_.foothold_freeze) {
        // Late in the swing the foothold is kept: the foot is committed.
        lp.foothold = was.to;
        lp.swing.to = was.to;
        lp.swing.from = was.from;
      } else {
        // Earlier, the new foothold is taken, and the start moved so that the foot target stays
        // where it is now: from' + q(s)(to' − from') = from + q(s)(to − from).
        const double q = swingBlend(s).q;
        lp.swing.from = was.from + q / (1 - q) * (was.to - lp.swing.to);
      }
    } else {
      lp.swing.from = in.feet[leg];
      lp.swing.t_lift = lt.lift[leg];
    }
  }
}

// Feet of every schedule phase (measured until the leg lands, then the foothold; a leg that lands
// twice in the horizon lands the second time at its reference-velocity foothold) and the support
// polygon of each.
void Planner::supportStage(const PlannerInput& in, const MotionCommand& c, const LegTimes& lt,
                           const FootholdProblem& fp, Plan& out, std::vector<PhaseFeet>& feet) const {
  feet.resize(out.schedule.size());
  out.polygons.resize(out.schedule.size());
  for (int leg = 0; leg < kLegs; ++leg) {
    Eigen::Vector2d now = in.feet[leg].head<2>();
    bool was_stance = out.schedule.front().stance[leg];
    for (std::size_t i = 0; i < out.schedule.size(); ++i) {
      const bool st = out.schedule[i].stance[leg];
      if (st && !was_stance) {
        if (static_cast<int>(i) == lt.touch_phase[leg]) {
          now = out.legs[leg].foothold.head<2>();
        } else {
          now = footholdReferences(fp, leg).velocity + (hipAt(c, leg, out.schedule[i].start) - fp.legs[leg].hip_xy);
        }
      }
      feet[i][leg] = now;
      was_stance = st;
    }
  }
  for (std::size_t i = 0; i < out.schedule.size(); ++i) {
    std::array<Eigen::Vector2d, kLegs> pts;
    int n = 0;
    for (int leg = 0; leg < kLegs; ++leg)
      if (out.schedule[i].stance[leg]) pts[n++] = feet[i][leg];
    out.polygons[i] = supportPolygon(std::span<const Eigen::Vector2d>(pts.data(), n));
  }
}

// Where the path regularizer starts: where the previous plan's has got to by now, kept within
// path_memory of the CoM (PlannerConfig says why); at the CoM when there is no previous plan or
// it is past its horizon, as when a walk starts again.
// Not, as the method notes have it, the footprint centre: from the centre of the four feet less
// their nominal offsets, with the stance centred, the trot tracked 1 m/s at 0.022 m/s RMS instead
// of 0.013 and the flying trots at 0.10-0.11 instead of 0.065-0.082. The hard ZMP rows keep the
// CoM over its support either way.
Eigen::Vector2d Planner::pathStart(const PlannerInput& in, const Plan* previous) const {
  const Eigen::Vector2d p_com = in.p_com.head<2>();
  if (previous == nullptr || !previous->valid || config_.path_memory <= 0.0) return p_com;
  const double t = std::max(0.0, in.time - previous->t0);
  if (t > previous->duration()) return p_com;
  Eigen::Vector2d d = previous->path_start + arcDisplacement(previous->v_ref_world, previous->yaw_rate, t) - p_com;
  if (d.norm() > config_.path_memory) d *= config_.path_memory / d.norm();
  return p_com + d;
}

// The CoM motion over those polygons; false if it is no plan (a solver failure, or ZMP rows or
// z overshoot beyond their limits).
bool Planner::comStage(const PlannerInput& in, const Plan* previous, const MotionCommand& c, double ground,
                       const std::vector<PhaseFeet>& feet, Plan& out) {
  ComProblem cp;
  setSegments(out.schedule, feet, config_.max_segment, cp);
  cp.p0 = in.p_com;
  cp.v0 = in.v_com;
  cp.path_start = pathStart(in, previous);
  out.path_start = cp.path_start;
  cp.v_ref = out.v_ref_world;
  cp.yaw_rate = c.yaw_rate;
  cp.height = c.height;
  // `ground` is under the CoM; the problem's plane is written from the path's start.
  cp.ground_height = ground + out.base_slope.dot(cp.path_start - in.p_com.head<2>());
  cp.ground_gradient = out.base_slope;
  cp.weights = config_.weights;
  cp.zmp_margin = config_.zmp_margin;
  const bool warm = previous != nullptr && previous->valid;
  out.info = com_.solve(cp, out.com, warm ? &previous->com : nullptr, warm ? in.time - previous->t0 : 0.0);
  // The overshoot the plan starts with (a CoM below or above its height) is not the plan's doing:
  // refusing it left a sagging bound on the end of its last plan, its front legs never landing.
  const double start_overshoot = std::abs(in.p_com.z() - ground - c.height);
  return out.info.ok && out.info.max_violation <= config_.max_zmp_violation &&
         out.info.overshoot <= config_.max_overshoot + start_overshoot;
}

// Joint targets along the plan, each knot's IK warm-started from the one before.
void Planner::jointTargetStage(const PlannerInput& in, Plan& out) {
  out.knots.clear();
  Eigen::Matrix<double, model::kJoints, 1> q_prev = robot_.config.nominal_joints;  // the constructor checked the size
  const int n_knots =
      config_.knot_interval > 0 ? static_cast<int>(std::ceil(out.duration() / config_.knot_interval)) + 1 : 0;
  for (int k = 0; k < n_knots; ++k) {
    const double t = std::min(k * config_.knot_interval, out.duration());
    const Eigen::Matrix3d R_WB = out.baseOrientation(t);
    const Eigen::Vector3d p_WB = out.com.at(t).p - R_WB * p_BC_nominal_;
    JointKnot knot;
    knot.t = t;
    knot.q = q_prev;
    for (int leg = 0; leg < kLegs && leg < static_cast<int>(robot_.config.legs.size()); ++leg) {
      const model::Leg& l = robot_.config.legs[leg];
      const Eigen::Vector3d p_W = model::footCentre(robot_.config, out.foot(leg, t, in.feet).p);
      Eigen::Vector3d ql(q_prev[l.joints[0]], q_prev[l.joints[1]], q_prev[l.joints[2]]);
      ik_.solve(leg, R_WB.transpose() * (p_W - p_WB), ql);
      for (int i = 0; i < 3; ++i) knot.q[l.joints[i]] = ql[i];
    }
    q_prev = knot.q;
    out.knots.push_back(knot);
  }
}

void Planner::plan(const PlannerInput& in, const Plan* previous, Plan& out) {
  const auto t_start = std::chrono::steady_clock::now();
  out.valid = false;
  if (!acceptsInput(in)) return;
  out.t0 = in.time;
  out.yaw0 = in.yaw;
  const Horizon horizon = contactStage(in, out);
  const double ground = groundStage(in, previous, out);
  FootholdProblem fp = footholdProblem(in, out);
  const MotionCommand command = commandStage(in, fp, out);
  const LegTimes times = footholdStage(in, previous, horizon, command, fp, out);
  swingStage(in, previous, horizon, times, out);
  supportStage(in, command, times, fp, out, phase_feet_);
  if (!comStage(in, previous, command, ground, phase_feet_, out)) return;
  jointTargetStage(in, out);
  out.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.valid = true;
}

}  // namespace pronk::planning
