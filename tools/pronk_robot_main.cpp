// pronk-robot init URDF: a robot config for a quadruped from the URDF its maker publishes. It
// finds the legs in the kinematic tree, their roles and feet, computes a nominal stance, takes
// joint limits from the URDF with margins, picks an actuator table per joint by torque and speed,
// maps one CAN bus per leg, scales the gains to the robot, writes the config, loads it back the
// way every tool will, and says what it inferred and what the user must check on the robot.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"
#include "core/model/leg_geometry.hpp"
#include "core/model/robot_config.hpp"
#include "core/model/urdf_loader.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "tools/cli.hpp"

namespace {

using namespace pronk::model;
using pronk::InputError;

// The nominal stance: each foot under its hip with the leg at this fraction of its length (the
// a30's own stance is at 0.825).
constexpr double kStanceExtension = 0.8;
// Joint limits: this far inside the URDF's, and never wider than a turn (a joint the URDF lets
// spin, ANYmal's ±9.42 rad, would let the safety monitor's limit check pass anything).
constexpr double kLimitMargin = 0.05;
// A knee stays on its side of straight: from this far past straight to kMaxFold + margin.
constexpr double kKneeStraightMargin = 0.05;
// A mesh foot's contact sphere, when the URDF gives none: this fraction of the leg's length.
constexpr double kGuessedFootRadius = 0.04;

enum class Knees { kLimits, kBack, kIn, kOut };

struct Inferred {
  std::vector<std::string> lines;   // what was found, for the user to read
  std::vector<std::string> checks;  // what the user must check
  void said(const std::string& s) { lines.push_back(s); }
  void check(const std::string& s) { checks.push_back(s); }
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// The common start of the leg's joint names, without a trailing separator: "LF_HAA", "LF_HFE",
// "LF_KFE" give "LF"; "FR_hip_joint", "FR_thigh_joint", "FR_calf_joint" give "FR".
std::string commonPrefix(const std::vector<std::string>& names) {
  std::string p = names.front();
  for (const std::string& n : names) {
    std::size_t k = 0;
    while (k < p.size() && k < n.size() && p[k] == n[k]) ++k;
    p.resize(k);
  }
  while (!p.empty() && (p.back() == '_' || p.back() == '-' || p.back() == '/')) p.pop_back();
  return p;
}

// The leg's foot among the frames on its last body: the one with a sphere collision, else one
// named "foot", else the one farthest from the body's origin.
int findFoot(const Model& m, int body) {
  int best = -1;
  int best_rank = -1;
  double best_far = -1.0;
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    const Frame& fr = m.frames[f];
    if (fr.body != body) continue;
    const bool sphere = std::any_of(m.collisions.begin(), m.collisions.end(), [&](const Collision& c) {
      return c.link == fr.name && c.shape == Collision::Shape::kSphere;
    });
    const int rank = sphere ? 2 : (lower(fr.name).find("foot") != std::string::npos ? 1 : 0);
    const double far = fr.p_BF.norm();
    if (rank > best_rank || (rank == best_rank && far > best_far)) {
      best = static_cast<int>(f);
      best_rank = rank;
      best_far = far;
    }
  }
  return best;
}

// The weakest table that covers the joint's torque and speed (the finest steps); if none does,
// the strongest of those fast enough (the torque is capped, the joint still moves), and if none is
// fast enough, the fastest.
const pronk::can::mit::ActuatorRanges& chooseActuator(double effort, double velocity, const std::string& joint,
                                                      Inferred& out) {
  using pronk::can::mit::ActuatorRanges;
  // The fallback's order: fast enough first, then the strongest of those, or else the fastest.
  auto rank = [&](const ActuatorRanges& a) {
    const bool fast = a.v.max >= velocity;
    return std::pair{fast, fast ? a.t.max : a.v.max};
  };
  const ActuatorRanges* best = nullptr;
  const ActuatorRanges* fallback = nullptr;
  for (const auto& a : pronk::can::mit::actuatorTable()) {
    if (a.protocol != pronk::can::mit::Protocol::kMit) continue;  // init writes MIT-mode motor maps
    if (!fallback || rank(a) > rank(*fallback)) fallback = &a;
    if (a.t.max >= effort && a.v.max >= velocity && (!best || a.t.max < best->t.max)) best = &a;
  }
  if (!best) {
    out.check(joint + ": no actuator table covers the URDF's " + fmt(effort) + " N·m and " + fmt(velocity) +
              " rad/s; took " + std::string(fallback->model) +
              " (its limits cap the joint's); add your actuator's table to firmware_if/mit_protocol.cpp");
    return *fallback;
  }
  return *best;
}

struct Written {
  std::string text;
  Inferred inferred;
};

// Torque and speed for every joint in place of the URDF's (0: the URDF's).
struct Ratings {
  double effort = 0.0;
  double velocity = 0.0;
};

Written infer(const std::string& urdf_path, const std::string& out_path, const std::string& name, Knees knees,
              const Ratings& ratings) {
  Written w;
  Inferred& inf = w.inferred;
  Robot robot;
  robot.model = loadUrdfFile(urdf_path);
  const Model& m = robot.model;
  if (m.nj != kJoints) {
    throw InputError(urdf_path, "has " + std::to_string(m.nj) + " movable joints; a quadruped of this stack has " +
                                    std::to_string(kJoints) + " (three per leg)");
  }
  // Legs: the bodies three movable joints from the base.
  std::vector<int> shanks;
  for (int b = 1; b < m.nbodies(); ++b)
    if (m.support[b].size() == 3) shanks.push_back(b);
  if (shanks.size() != kLegs) {
    throw InputError(urdf_path, "has " + std::to_string(shanks.size()) +
                                    " chains of three joints from the base; a quadruped has 4 (each leg hip, thigh, "
                                    "shank)");
  }
  Data data(m);
  forwardKinematics(m, data, m.neutralConfiguration());
  struct Found {
    Leg leg;
    std::vector<int> bodies;  // hip to foot
  };
  std::vector<Found> found;
  for (int b : shanks) {
    Found f;
    f.bodies.assign(m.support[b].rbegin(), m.support[b].rend());
    const Eigen::Vector3d hip = data.p_AB[f.bodies.front()];
    const bool front = hip.x() > 0, left = hip.y() > 0;
    f.leg.role =
        front ? (left ? LegRole::kFrontLeft : LegRole::kFrontRight) : (left ? LegRole::kHindLeft : LegRole::kHindRight);
    std::vector<std::string> joint_names;
    for (int body : f.bodies) joint_names.push_back(m.joint_names[m.joint_index[body]]);
    f.leg.name = commonPrefix(joint_names);
    const int foot = findFoot(m, b);
    f.leg.foot_link = m.frames[foot].name;
    found.push_back(f);
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) { return a.leg.role < b.leg.role; });
  for (int k = 0; k < kLegs; ++k) {
    if (static_cast<int>(found[k].leg.role) != k) {
      throw InputError(urdf_path,
                       "the hips are not two ahead of the base origin and two behind, one left and one "
                       "right at each end; the legs' roles cannot be told");
    }
  }
  for (Found& f : found)
    if (f.leg.name.empty() ||
        std::count_if(found.begin(), found.end(), [&](const Found& g) { return g.leg.name == f.leg.name; }) > 1)
      f.leg.name = kRoleLabels[static_cast<int>(f.leg.role)];

  // The robot in memory, in role order, to reuse the model's leg geometry.
  std::vector<std::string> order;
  for (const Found& f : found)
    for (int body : f.bodies) order.push_back(m.joint_names[m.joint_index[body]]);
  robot.model = loadUrdfFile(urdf_path, order);
  RobotConfig& cfg = robot.config;
  cfg.urdf_path = urdf_path;
  cfg.joint_limits = robot.model.limits;
  cfg.nominal_joints = Eigen::VectorXd::Zero(kJoints);
  int next = 0;
  for (Found& f : found) {
    Leg leg = f.leg;
    for (int k = 0; k < 3; ++k) leg.joints.push_back(next++);
    leg.foot_frame = robot.model.frameIndex(leg.foot_link);
    cfg.legs.push_back(leg);
  }
  const Model& model = robot.model;

  // Feet: a sphere on the foot link, or a guessed one.
  double leg_length = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) leg_length = std::max(leg_length, legFold(robot, leg).length);
  std::vector<std::string> contact(kLegs);
  for (int leg = 0; leg < kLegs; ++leg) {
    const Leg& l = cfg.legs[leg];
    double radius = -1.0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Collision& c : model.collisions)
      if (c.link == l.foot_link && c.shape == Collision::Shape::kSphere) {
        radius = c.size.x();
        const Frame& fr = model.frames[l.foot_frame];
        centre = fr.R_BF.transpose() * (c.p_BG - fr.p_BF);
      }
    if (radius < 0) {
      radius = std::round(1000.0 * kGuessedFootRadius * leg_length) / 1000.0;
      contact[leg] = ", contact: {radius: " + fmt(radius) + ", centre: [0, 0, 0]}";
      inf.check(l.name + ": the foot link " + l.foot_link +
                " has no sphere collision; its contact sphere is a guess (" + fmt(radius) +
                " m at the link's origin): measure the foot and set legs[].contact");
    } else if (centre.norm() > 1e-9) {
      // As the loader will: the foot frame at the sphere's centre.
      const Frame link = model.frames[l.foot_frame];
      robot.model.frames.push_back(
          Frame{l.foot_link + "/contact_centre", link.body, link.R_BF, link.p_BF + link.R_BF * centre});
      cfg.legs[leg].foot_frame = static_cast<int>(robot.model.frames.size()) - 1;
      inf.said(l.name + ": foot sphere of " + fmt(radius) + " m, its centre " + fmt(100 * centre.norm(), 3) +
               " cm from " + l.foot_link + "'s origin (the loader puts the foot frame at the centre)");
    }
    cfg.foot_radius = radius;
  }

  // Knees: the side each folds to.
  for (int leg = 0; leg < kLegs; ++leg) {
    Leg& l = cfg.legs[leg];
    const int knee = l.joints[2];
    const LegFold fold = legFold(robot, leg);
    // Which way the knee points when it bends toward +1: a foot that moves forward means the knee
    // points back.
    Eigen::VectorXd q = cfg.nominal_joints;
    q[knee] = fold.straight_knee;
    const double x_straight = footUnderHip(robot, leg, q).x();
    q[knee] = fold.straight_knee + 0.3;
    const int plus_points_back = footUnderHip(robot, leg, q).x() > x_straight ? 1 : -1;
    const bool front = isFront(l.role);
    const JointLimits& lim = model.limits[knee];
    int sign = 0;
    const char* why = "";
    if (knees == Knees::kLimits) {
      if (lim.q_max <= fold.straight_knee + 0.1) {
        sign = -1;
        why = "its URDF limits";
      } else if (lim.q_min >= fold.straight_knee - 0.1) {
        sign = 1;
        why = "its URDF limits";
      }
    }
    if (sign == 0) {
      const bool back = knees == Knees::kBack || (knees != Knees::kOut && front) || (knees == Knees::kOut && !front);
      sign = back ? plus_points_back : -plus_points_back;
      why = knees == Knees::kLimits ? "a guess: its URDF limits allow both" : "--knees";
      if (knees == Knees::kLimits) {
        inf.check(l.name + ": the knee may bend either way by the URDF; taken to point " +
                  std::string(back ? "back" : "forward") +
                  " (knees in, as ANYmal and Solo stand). Otherwise run again with --knees back (or out)");
      }
    }
    inf.said(l.name + ": knee " + model.joint_names[knee] + " points " +
             (sign == plus_points_back ? "back" : "forward") + " (" + why + "), straight at " +
             fmt(fold.straight_knee, 3) + " rad");
    // Limits: the URDF's with margins, within a turn; the knee on its side of straight.
    for (int j : l.joints) {
      JointLimits& c = cfg.joint_limits[j];
      c.q_min = std::max(c.q_min, -M_PI) + kLimitMargin;
      c.q_max = std::min(c.q_max, M_PI) - kLimitMargin;
    }
    JointLimits& kl = cfg.joint_limits[knee];
    if (sign < 0) {
      kl.q_max = std::min(kl.q_max, fold.straight_knee - kKneeStraightMargin);
      kl.q_min = std::max(kl.q_min, fold.straight_knee - kMaxFold - kLimitMargin);
    } else {
      kl.q_min = std::max(kl.q_min, fold.straight_knee + kKneeStraightMargin);
      kl.q_max = std::min(kl.q_max, fold.straight_knee + kMaxFold + kLimitMargin);
    }
    // The stance: the knee bent until the leg reaches kStanceExtension of its length, then the
    // hip pitched to put the foot under it.
    const double want = kStanceExtension * fold.length;
    double t0 = 0.0, t1 = std::abs(sign < 0 ? kl.q_min - fold.straight_knee : kl.q_max - fold.straight_knee);
    Eigen::VectorXd qs = cfg.nominal_joints;
    for (int it = 0; it < 60; ++it) {
      const double t = 0.5 * (t0 + t1);
      qs[knee] = fold.straight_knee + sign * t;
      (planarReach(robot, leg, qs) > want ? t0 : t1) = t;
    }
    qs[knee] = fold.straight_knee + sign * 0.5 * (t0 + t1);
    qs[l.joints[0]] = std::clamp(0.0, cfg.joint_limits[l.joints[0]].q_min, cfg.joint_limits[l.joints[0]].q_max);
    cfg.nominal_joints = qs;
    cfg.nominal_joints[l.joints[1]] = hipPitchWithFootUnderHip(robot, leg, cfg.nominal_joints);
  }
  // The base height that puts the soles on the ground.
  Data d(model);
  Eigen::VectorXd q = model.neutralConfiguration();
  q.tail(model.nj) = cfg.nominal_joints;
  forwardKinematics(model, d, q);
  double sole = 0.0;
  for (const Leg& l : cfg.legs) sole += contactPoint(cfg, d.p_WF[l.foot_frame]).z() / kLegs;
  const double base_height = -sole;
  inf.said("nominal stance: feet under the hips, legs at " + fmt(100 * kStanceExtension, 3) + " % of their " +
           fmt(leg_length, 3) + " m, base " + fmt(base_height, 3) + " m above the ground");
  inf.check("the nominal stance is computed, not the maker's: compare it with the robot's own standing pose");

  // Motors: one bus per leg, ids 1..3 hip to foot; an actuator table by torque and speed.
  std::ostringstream limits, motors;
  for (int leg = 0; leg < kLegs; ++leg) {
    const Leg& l = cfg.legs[leg];
    for (int k = 0; k < 3; ++k) {
      const int j = l.joints[k];
      const std::string& jn = model.joint_names[j];
      const JointLimits& u = model.limits[j];
      double effort = std::isfinite(u.effort) && u.effort > 0 ? u.effort : 0.0;
      double velocity = std::isfinite(u.velocity) && u.velocity > 0 ? u.velocity : 0.0;
      if (ratings.effort > 0) effort = effort > 0 ? std::min(effort, ratings.effort) : ratings.effort;
      if (ratings.velocity > 0) velocity = velocity > 0 ? std::min(velocity, ratings.velocity) : ratings.velocity;
      const auto& a = chooseActuator(effort, velocity, jn, inf);
      const double e = std::min(effort > 0 ? effort : a.t.max, a.t.max);
      const double v = std::min(velocity > 0 ? velocity : a.v.max, a.v.max);
      JointLimits& c = cfg.joint_limits[j];
      limits << "  " << jn << ": {position: [" << fmt(c.q_min) << ", " << fmt(c.q_max) << "], velocity: " << fmt(v)
             << ", effort: " << fmt(e) << "}\n";
      motors << "  " << jn << ": {bus: " << leg << ", id: " << k + 1 << ", model: " << a.model
             << ", direction: 1, zero_offset: 0.0}\n";
    }
  }
  inf.check("motors: bus " + std::string("0..3") +
            " one per leg in role order, ids 1..3 hip to foot, direction +1 and zero offset 0 are placeholders: "
            "set them from the robot's wiring and calibration before any motor is enabled");
  inf.check("actuator models are chosen by the URDF's torque and speed: name the tables of the drivers fitted");

  const RobotGains g = scaledGains(leg_length, model.total_mass);
  inf.said("gains: the a30's scaled to legs of " + fmt(leg_length, 3) + " m and " + fmt(model.total_mass, 4) +
           " kg (swing height " + fmt(g.swing_height, 3) + " m)");
  inf.check("gains are scaled, not tuned: stand the robot up in the emulator and in a harness before walking it");

  // The text.
  std::filesystem::path rel = std::filesystem::relative(std::filesystem::absolute(urdf_path),
                                                        std::filesystem::absolute(out_path).parent_path());
  std::ostringstream y;
  y << "# Written by pronk-robot init from " << urdf_path << ".\n"
    << "# Schema: config/robots/README.md. Check every line marked CHECK in the tool's output.\n"
    << "name: " << name << "\n"
    << "urdf: " << rel.string() << "\n\n"
    << "# Legs in role order; each names its joints hip to foot and its foot link.\n"
    << "legs:\n";
  for (int leg = 0; leg < kLegs; ++leg) {
    const Leg& l = cfg.legs[leg];
    y << "  - {name: " << l.name << ", role: " << kRoleNames[leg] << ", joints: [";
    for (int k = 0; k < 3; ++k) y << (k ? ", " : "") << model.joint_names[l.joints[k]];
    y << "], foot: " << l.foot_link << contact[leg] << "}\n";
  }
  y << "\n# Feet under the hips, legs at " << fmt(100 * kStanceExtension, 3) << " % of their length.\n"
    << "nominal_stance:\n  base_height: " << fmt(base_height, 4) << "\n  joint_positions:\n";
  for (const Leg& l : cfg.legs) {
    y << "    " << l.name << ": [";
    for (int k = 0; k < 3; ++k) y << (k ? ", " : "") << fmt(cfg.nominal_joints[l.joints[k]]);
    y << "]\n";
  }
  y << "\n# The URDF's limits, " << kLimitMargin << " rad inside, within a turn; knees on their side of straight.\n"
    << "joint_limits:\n"
    << limits.str() << "\n# CHECK: buses, ids, directions and zero offsets are placeholders.\n"
    << "motors:\n"
    << motors.str() << "\nimu: {bus: 4}\n\n"
    << "# The a30's tuning scaled to this robot (model::scaledGains).\n"
    << "gains:\n"
    << "  swing_height: " << fmt(g.swing_height) << "\n"
    << "  stand_up_time: " << fmt(g.stand_up_time) << "\n"
    << "  contact_force: " << fmt(g.contact_force) << "\n"
    << "  touch_down_speed: " << fmt(g.touch_down_speed) << "\n"
    << "  touch_down_depth: " << fmt(g.touch_down_depth) << "\n"
    << "  slip_speed: " << fmt(g.slip_speed) << "\n";
  auto vec = [&](const char* k, const Eigen::Vector3d& v) {
    y << "  " << k << ": [" << fmt(v.x()) << ", " << fmt(v.y()) << ", " << fmt(v.z()) << "]\n";
  };
  vec("base_kp", g.base_kp);
  vec("base_kd", g.base_kd);
  vec("orientation_kp", g.orientation_kp);
  vec("orientation_kd", g.orientation_kd);
  y << "  swing_kp: " << fmt(g.swing_kp) << "\n  swing_kd: " << fmt(g.swing_kd) << "\n  friction: " << fmt(g.friction)
    << "\n";
  w.text = y.str();
  std::string found_legs;
  for (const Leg& l : cfg.legs)
    found_legs += (found_legs.empty() ? "" : ", ") + l.name + " " + kRoleNames[static_cast<int>(l.role)] + " (foot " +
                  l.foot_link + ")";
  inf.said("legs found: " + found_legs);
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Robot configs for Pronk."};
  app.require_subcommand(1);
  CLI::App* init = app.add_subcommand(
      "init",
      "Writes a robot config for a 12-joint quadruped's URDF as its maker publishes it, prints what it "
      "inferred and what to check, and loads the config back as the controller will.");
  std::string urdf, out, name, knees_text = "limits";
  bool force = false;
  init->add_option("urdf", urdf, "the robot's URDF")->required()->check(CLI::ExistingFile);
  init->add_option("-o,--output", out, "the config to write (default: the URDF's name with .yaml, beside it)");
  init->add_option("--name", name, "the robot's name (default: the URDF's robot name)");
  init->add_option("--knees", knees_text,
                   "which way knees point where the URDF's limits allow both: back (every knee), in (front "
                   "back, hind forward: ANYmal, Solo), out; limits (default): from the limits, else in")
      ->check(CLI::IsMember({"limits", "back", "in", "out"}));
  Ratings ratings;
  init->add_option("--effort", ratings.effort,
                   "every joint's torque limit, N·m, in place of a larger one in the URDF (a placeholder such as "
                   "Solo-12's 1000)")
      ->check(CLI::PositiveNumber);
  init->add_option("--velocity", ratings.velocity, "every joint's speed limit, rad/s, likewise")
      ->check(CLI::PositiveNumber);
  init->add_flag("--force", force, "overwrite an existing config");
  PRONK_CLI_PARSE(app, argc, argv);

  try {
    if (out.empty()) out = (std::filesystem::path(urdf).replace_extension(".yaml")).string();
    if (std::filesystem::exists(out) && !force) throw InputError(out, "exists; --force to overwrite it");
    const Knees knees = knees_text == "back"  ? Knees::kBack
                        : knees_text == "in"  ? Knees::kIn
                        : knees_text == "out" ? Knees::kOut
                                              : Knees::kLimits;
    if (name.empty()) name = loadUrdfFile(urdf).name;
    const Written w = infer(urdf, out, name, knees, ratings);
    std::ofstream(out) << w.text;
    // Loaded back as every tool loads it: the config is never one the controller would refuse.
    Robot robot;
    try {
      robot = loadRobot(out);
    } catch (const InputError& e) {
      std::fprintf(stderr, "pronk-robot: wrote %s, but it does not load: %s\n", out.c_str(), e.what());
      return 1;
    }
    std::printf("pronk-robot: wrote %s (%s, %.3f kg)\n", out.c_str(), robot.config.name.c_str(),
                robot.model.total_mass);
    for (const std::string& s : w.inferred.lines) std::printf("  %s\n", s.c_str());
    for (const std::string& s : robot.model.load_report) std::printf("  loading: %s\n", s.c_str());
    std::printf("CHECK before the robot moves:\n");
    for (const std::string& s : w.inferred.checks) std::printf("  CHECK %s\n", s.c_str());
    std::printf("Next: pronk-model %s --summary; then stand it up in the emulator (README, Adding your robot).\n",
                out.c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "pronk-robot: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-robot: %s: %s\n", urdf.c_str(), e.what());
    return 2;
  }
  return 0;
}
