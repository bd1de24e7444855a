#include "core/planning/planner.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"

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
  if (knots.empty() || q.size() != 12) return false;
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
  for (int leg = 0; leg < kLegs; ++leg) {
    in.feet[leg] = data.p_WF[robot.config.legs[leg].foot_frame];
    in.feet[leg].z() -= robot.config.foot_radius;  // the contact point, not the sphere's centre
  }
  in.ground_feet = in.feet;
  return in;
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
  for (int leg = 0; leg < kLegs; ++leg) {
    next.feet[leg] = plan.foot(leg, tau, in.feet).p;
    if (plan.inStance(leg, tau)) next.ground_feet[leg] = next.feet[leg];
  }
  advanceGaitClock(next, tau);
  return next;
}

Planner::Planner(const model::Robot& robot, const PlannerConfig& config)
    : robot_(robot),
      config_(config),
      com_(config.solver, config.com),
      footholds_(config.reach_vertices, config.foothold_weights),
      ik_(robot) {
  if (robot.model.nj != 12 || robot.config.legs.size() != kLegs)
    throw InputError(robot.config.config_path, "the planner needs 4 legs of 3 joints");
  // Nominal geometry from the model: hips (first joint of each leg), CoM, leg length.
  const model::Model& m = robot.model;
  model::Data data(m);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  model::forwardKinematics(m, data, q);
  const Eigen::Vector3d p_WB = q.head<3>();
  const Eigen::Vector3d p_WC = model::centerOfMass(m, data, q);
  p_BC_nominal_ = p_WC - p_WB;
  double foot_z = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const model::Leg& l = robot.config.legs[leg];
    // The leg's "hip" for footholds: the nominal foot, under the hip's pitch joint (lateral
    // offsets in the links included), so the default foothold is where the leg stands.
    p_BH_[leg] = data.p_WF[l.foot_frame] - p_WB;
    p_BH_[leg].z() = data.p_AB[m.joint_body[l.joints[1]]].z();
    p_CH_[leg] = p_BH_[leg].head<2>() - p_BC_nominal_.head<2>();
    foot_z += data.p_WF[l.foot_frame].z() / kLegs;
  }
  // The leg's extension: from the hip's pitch joint (the second) to the foot's centre with every
  // joint at zero, where the bundled robots' legs hang straight down (only the vertical part
  // counts: lateral offsets in the links do not lengthen the leg).
  model::Data zero(m);
  Eigen::VectorXd q0 = q;
  q0.tail(m.nj).setZero();
  model::forwardKinematics(m, zero, q0);
  max_leg_length_ = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const model::Leg& l = robot.config.legs[leg];
    const double len = zero.p_AB[m.joint_body[l.joints[1]]].z() - (zero.p_WF[l.foot_frame].z() - p_WB.z());
    max_leg_length_ = leg == 0 ? len : std::min(max_leg_length_, len);
  }
  // The hip pitch joint above the foot's centre at the nominal stance, and the reach and height
  // limits that follow from it (the legs stretch to reach_fraction of their length).
  hip_height_ =
      std::max(0.05, robot.config.nominal_base_height + data.p_AB[m.joint_body[robot.config.legs[0].joints[1]]].z() -
                         robot.config.foot_radius);
  reach_length_ = config.reach_fraction * max_leg_length_;
  nominal_height_ = p_WC.z() - foot_z + robot.config.foot_radius;
}

Planner::~Planner() = default;

void Planner::plan(const PlannerInput& in, const Plan* previous, Plan& out) {
  const auto t_start = std::chrono::steady_clock::now();
  out.valid = false;
  if (in.gait == nullptr || !in.p_com.allFinite() || !in.v_com.allFinite() || !in.v_ref.allFinite() ||
      !std::isfinite(in.yaw) || !std::isfinite(in.yaw_rate) || !std::isfinite(in.phase) ||
      !std::isfinite(in.stance_lead))
    return;
  for (int leg = 0; leg < kLegs; ++leg)
    if (!in.feet[leg].allFinite() || !in.ground_feet[leg].allFinite()) return;
  const Gait& gait = *in.gait;
  const double horizon = config_.horizon_cycles * gait.cycle;
  // A transition's remaining full stance, then the gait.
  const double lead = std::clamp(in.stance_lead, 0.0, horizon);
  out.schedule.clear();
  if (lead > 1e-9) out.schedule.push_back({0.0, lead, ContactState{true, true, true, true}});
  if (horizon - lead > 1e-9) {
    for (ContactPhase p : contactSchedule(gait, in.phase, horizon - lead, in.next)) {
      p.start += lead;
      p.end += lead;
      if (!out.schedule.empty() && out.schedule.back().stance == p.stance) {
        out.schedule.back().end = p.end;
      } else {
        out.schedule.push_back(p);
      }
    }
  }
  out.t0 = in.time;
  out.yaw0 = in.yaw;
  // The CoM height asked for, within what the legs reach and above half the nominal height.
  const double height = in.height > 0 ? std::clamp(in.height, 0.5 * nominal_height_,
                                                   nominal_height_ + std::max(0.0, reach_length_ - hip_height_))
                                      : nominal_height_;

  // Ground: the plane through where the feet last stood, or, when they lie on no one plane (a
  // step), level at the stance feet's mean height. The CoM height is taken from it under the CoM.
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
  const double ground = out.terrain.heightAt(in.p_com.head<2>());

  // Cap the command at what the legs reach: the velocity foothold lands half a stance ahead.
  FootholdProblem fp;
  fp.max_leg_length = reach_length_;
  fp.pendulum_gain = config_.pendulum_gain;
  for (FootholdLeg& l : fp.legs) l.hip_height = hip_height_;
  double v_max = 0.0;
  bool any_swing = false;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!gait.swings[leg]) continue;
    const double stance = (1.0 - wrap01(gait.touch_down[leg] - gait.lift_off[leg])) * gait.cycle;
    const double v = 2 * FootholdOptimizer::reachRadius(fp, leg) / std::max(stance, 1e-3);
    v_max = any_swing ? std::min(v_max, v) : v;
    any_swing = true;
  }
  Eigen::Vector2d v_ref = in.v_ref;
  if (v_ref.norm() > config_.speed_margin * v_max) v_ref *= config_.speed_margin * v_max / v_ref.norm();
  out.v_ref_world = Eigen::Rotation2Dd(in.yaw) * v_ref;
  const double yaw_rate = any_swing ? in.yaw_rate : 0.0;
  out.yaw_rate = yaw_rate;

  // The base (CoM) predicted at the commanded velocity, for the hips at touch-down.
  auto predict = [&](double t) {
    Eigen::Vector2d c = in.p_com.head<2>();
    const int n = 10;
    for (int i = 0; i < n; ++i) c += Eigen::Rotation2Dd(in.yaw + yaw_rate * (i + 0.5) * t / n) * v_ref * (t / n);
    return c;
  };
  auto hipAt = [&](int leg, double t) {
    const Eigen::Rotation2Dd R(in.yaw + yaw_rate * t);
    return Eigen::Vector2d(predict(t) + R * p_CH_[leg]);
  };

  // Per leg: lift-off and touch-down in the horizon, and the first foothold from the QP.
  const double t_cycle_end = lead + (1.0 - wrap01(in.phase)) * gait.cycle;
  std::array<double, kLegs> t_lift{}, t_touch{};
  std::array<int, kLegs> touch_phase{};
  for (int leg = 0; leg < kLegs; ++leg) {
    LegPlan& lp = out.legs[leg];
    lp = LegPlan{};
    touch_phase[leg] = -1;
    std::size_t i = 0;
    while (i < out.schedule.size() && out.schedule[i].stance[leg]) ++i;
    if (i == out.schedule.size()) continue;  // in stance over the whole horizon
    lp.swings = true;
    t_lift[leg] = out.schedule[i].start;
    std::size_t j = i;
    while (j < out.schedule.size() && !out.schedule[j].stance[leg]) ++j;
    if (j < out.schedule.size()) {
      t_touch[leg] = out.schedule[j].start;
      touch_phase[leg] = static_cast<int>(j);
    } else {  // lands after the horizon: when the gait says
      const double ph_end = in.phase + (horizon - lead) / gait.cycle;
      t_touch[leg] = horizon + wrap01(gait.touch_down[leg] - ph_end) * gait.cycle;
    }
    FootholdLeg& fl = fp.legs[leg];
    fl.hip_xy = hipAt(leg, t_touch[leg]);
    // The gait the foot lands in: a pending one once the current cycle is done.
    const Gait& lands_in = in.next != nullptr && t_touch[leg] >= t_cycle_end - 1e-9 ? *in.next : gait;
    fl.stance_offset = Eigen::Rotation2Dd(in.yaw + yaw_rate * t_touch[leg]) *
                       Eigen::Vector2d((lands_in.stance_length - 1.0) * p_CH_[leg].x(), 0.0);
    fl.hip_velocity = in.v_com.head<2>();
    fl.stance_duration = (1.0 - wrap01(gait.touch_down[leg] - gait.lift_off[leg])) * gait.cycle;
    if (previous != nullptr && previous->valid && previous->legs[leg].swings &&
        std::abs(previous->t0 + previous->legs[leg].swing.t_touch - (in.time + t_touch[leg])) < 0.05)
      fl.previous = previous->legs[leg].foothold.head<2>();
  }
  fp.v_ref = out.v_ref_world;
  for (int leg = 0; leg < kLegs; ++leg)
    if (!out.legs[leg].swings) fp.legs[leg].hip_xy = in.feet[leg].head<2>();
  footholds_.solve(fp);

  for (int leg = 0; leg < kLegs; ++leg) {
    LegPlan& lp = out.legs[leg];
    if (!lp.swings) continue;
    const Eigen::Vector2d xy = footholds_.footholds()[leg];
    lp.foothold = Eigen::Vector3d(xy.x(), xy.y(), out.terrain.heightAt(xy));
    lp.swing.to = lp.foothold;
    lp.swing.t_touch = t_touch[leg];
    lp.swing.height = config_.swing_height;
    // A swing under way keeps where and when it started, so the foot target does not jump.
    const bool under_way = t_lift[leg] <= 0.0 && previous != nullptr && previous->valid && previous->legs[leg].swings &&
                           previous->t0 + previous->legs[leg].swing.t_lift <= in.time;
    if (under_way) {
      const SwingSpec& was = previous->legs[leg].swing;
      lp.swing.t_lift = previous->t0 + was.t_lift - in.time;
      lp.swing.t_touch = previous->t0 + was.t_touch - in.time;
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
      lp.swing.t_lift = t_lift[leg];
    }
  }

  // Feet of every schedule phase: measured until the leg lands, then the foothold; a leg that
  // lands twice in the horizon lands the second time at its reference-velocity foothold.
  std::vector<std::array<Eigen::Vector2d, kLegs>> feet(out.schedule.size());
  out.polygons.resize(out.schedule.size());
  for (int leg = 0; leg < kLegs; ++leg) {
    Eigen::Vector2d now = in.feet[leg].head<2>();
    bool was_stance = out.schedule.front().stance[leg];
    for (std::size_t i = 0; i < out.schedule.size(); ++i) {
      const bool st = out.schedule[i].stance[leg];
      if (st && !was_stance) {
        if (static_cast<int>(i) == touch_phase[leg]) {
          now = out.legs[leg].foothold.head<2>();
        } else {
          now = footholdReferences(fp, leg).velocity + (hipAt(leg, out.schedule[i].start) - fp.legs[leg].hip_xy);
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

  // The CoM motion over those polygons.
  ComProblem cp;
  setSegments(out.schedule, feet, config_.max_segment, cp);
  cp.p0 = in.p_com;
  cp.v0 = in.v_com;
  // The regularizer starts at the CoM, not (as DESIGN §4 has it) at the footprint centre. The
  // centre of the feet in stance is behind the CoM whenever the legs step short to speed up (the
  // pendulum term), so a path from there holds the robot back: a trot asked for 1 m/s settled
  // at 0.84. The footprint averaged over the horizon instead runs ahead by about v τ / 2. The
  // hard ZMP rows keep the CoM over its support either way.
  cp.path_start = in.p_com.head<2>();
  cp.v_ref = out.v_ref_world;
  cp.yaw_rate = yaw_rate;
  cp.height = height;
  cp.ground_height = ground;
  cp.weights = config_.weights;
  cp.zmp_margin = config_.zmp_margin;
  const bool warm = previous != nullptr && previous->valid;
  out.info = com_.solve(cp, out.com, warm ? &previous->com : nullptr, warm ? in.time - previous->t0 : 0.0);
  // The overshoot the plan starts with (a CoM below or above its height) is not the plan's doing:
  // refusing it left a sagging bound on the end of its last plan, its front legs never landing.
  const double start_overshoot = std::abs(in.p_com.z() - ground - height);
  if (!out.info.ok || out.info.max_violation > config_.max_zmp_violation ||
      out.info.overshoot > config_.max_overshoot + start_overshoot)
    return;

  // Joint targets along the plan, each knot's IK warm-started from the one before.
  out.knots.clear();
  Eigen::Matrix<double, 12, 1> q_prev;
  for (int j = 0; j < 12 && j < robot_.config.nominal_joints.size(); ++j) q_prev[j] = robot_.config.nominal_joints[j];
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
      Eigen::Vector3d p_W = out.foot(leg, t, in.feet).p;
      p_W.z() += robot_.config.foot_radius;  // the foot frame is the sphere's centre
      Eigen::Vector3d ql(q_prev[l.joints[0]], q_prev[l.joints[1]], q_prev[l.joints[2]]);
      ik_.solve(leg, R_WB.transpose() * (p_W - p_WB), ql);
      for (int i = 0; i < 3; ++i) knot.q[l.joints[i]] = ql[i];
    }
    q_prev = knot.q;
    out.knots.push_back(knot);
  }
  out.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.valid = true;
}

}  // namespace pronk::planning
