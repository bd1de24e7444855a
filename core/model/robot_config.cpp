#include "core/model/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "core/common/config_reader.hpp"
#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"
#include "core/model/leg_geometry.hpp"
#include "core/model/urdf_loader.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "firmware_if/odrive_protocol.hpp"

namespace pronk::model {
namespace {

using pronk::ConfigReader;

// Every joint of the model named once, as keys of a mapping; returns the nodes in q_j order.
std::vector<YAML::Node> perJoint(const ConfigReader& r, const YAML::Node& map, const std::string& where,
                                 const Model& model) {
  if (!map.IsMap()) r.fail(where, "must map each joint name to its entry");
  std::vector<YAML::Node> out(model.nj);
  for (const auto& kv : map) {
    const std::string name = kv.first.as<std::string>();
    const int k = model.jointIndex(name);
    if (k < 0) r.fail(where, "'" + name + "' is not a joint of the robot");
    out[k] = kv.second;
  }
  for (int k = 0; k < model.nj; ++k) {
    if (!out[k]) r.fail(where, "no entry for joint '" + model.joint_names[k] + "'");
  }
  return out;
}

// The legs as the config lists them, before the URDF is loaded.
struct LegEntry {
  Leg leg;
  std::vector<std::string> joints;
  std::string where;      // "legs[i]"
  std::size_t index = 0;  // in the config's list (a YAML::Node member would not survive sorting: its
                          // assignment copies content)
};

LegRole parseRole(const ConfigReader& r, const YAML::Node& node, const std::string& where) {
  const std::string name = r.as<std::string>(node, where);
  for (int k = 0; k < kLegs; ++k)
    if (name == kRoleNames[k]) return static_cast<LegRole>(k);
  r.fail(where, "'" + name + "' is not a leg role (" + roleList() + ")");
}

// Puts the config's contact sphere on the foot link, in place of any sphere the URDF gives it:
// for a foot whose collision is a mesh (left out by the loader) or another shape.
void addConfiguredContact(const ConfigReader& r, Model& model, const LegEntry& e, const YAML::Node& contact,
                          const std::string& where) {
  r.onlyKeys(contact, where, {"radius", "centre"});
  // A foot between a millimetre and half a metre across covers every robot this is meant for.
  const double radius = r.inRange(r.require(contact, "radius", where), where + ".radius", 0.001, 0.5);
  const YAML::Node c = r.require(contact, "centre", where);
  if (!c.IsSequence() || c.size() != 3) r.fail(where + ".centre", "must be [x, y, z], m, in the foot link's frame");
  const Eigen::Vector3d p_FG(r.finite(c[0], where + ".centre"), r.finite(c[1], where + ".centre"),
                             r.finite(c[2], where + ".centre"));
  const Frame& foot = model.frames[e.leg.foot_frame];
  // The sphere stands for the foot: the URDF's spheres and mesh boxes on the link go (a box
  // beside it would take the foot's load and leave the contact sphere's force short).
  const auto replaced = std::remove_if(model.collisions.begin(), model.collisions.end(), [&](const Collision& col) {
    return col.link == foot.name && (col.shape == Collision::Shape::kSphere || !col.mesh.empty());
  });
  const bool had_sphere = replaced != model.collisions.end();
  model.collisions.erase(replaced, model.collisions.end());
  Collision sphere;
  sphere.link = foot.name;
  sphere.body = foot.body;
  sphere.shape = Collision::Shape::kSphere;
  sphere.size = Eigen::Vector3d(radius, 0, 0);
  sphere.R_BG = foot.R_BF;
  sphere.p_BG = foot.p_BF + foot.R_BF * p_FG;
  model.collisions.push_back(sphere);
  std::ostringstream line;
  line << where << ": contact sphere of radius " << radius << " m at (" << p_FG.x() << ", " << p_FG.y() << ", "
       << p_FG.z() << ") in " << foot.name << ", from the config"
       << (had_sphere ? ", in place of the URDF's shapes there" : "");
  model.load_report.push_back(line.str());
}

// The leg's contact sphere: the one sphere collision of its foot link.
int footCollision(const ConfigReader& r, const Model& model, const Leg& leg, const std::string& where) {
  int found = -1;
  int count = 0;
  for (std::size_t i = 0; i < model.collisions.size(); ++i) {
    const Collision& c = model.collisions[i];
    if (c.link == leg.foot_link && c.shape == Collision::Shape::kSphere) {
      found = static_cast<int>(i);
      ++count;
    }
  }
  if (count == 0) {
    r.fail(where, "foot link '" + leg.foot_link +
                      "' has no sphere collision in the URDF; give its contact sphere as contact: {radius, centre}");
  }
  if (count > 1) {
    r.fail(where, "foot link '" + leg.foot_link + "' has " + std::to_string(count) +
                      " sphere collisions; say which touches the ground as contact: {radius, centre}");
  }
  return found;
}

// The foot frame at the contact sphere's centre: the link's frame when the sphere sits at its
// origin, else a frame added there (and said so).
int footCentreFrame(Model& model, const Leg& leg, const std::string& where) {
  const int link_frame = model.frameIndex(leg.foot_link);
  const Frame link = model.frames[link_frame];
  const Collision& sphere = model.collisions[leg.foot_collision];
  const double offset = (sphere.p_BG - link.p_BF).norm();
  if (offset < 1e-9) return link_frame;
  Frame centre{leg.foot_link + "/contact_centre", link.body, link.R_BF, sphere.p_BG};
  model.frames.push_back(centre);
  std::ostringstream line;
  line.precision(3);
  line << where << ": the contact sphere's centre is " << 100.0 * offset << " cm from " << leg.foot_link
       << "'s origin; the foot frame is " << centre.name << ", at the centre";
  model.load_report.push_back(line.str());
  return static_cast<int>(model.frames.size()) - 1;
}

// Each role must be where its name says: front hips ahead of hind ones, left hips left of the
// right hip at the same end (base axes, x forward, y left, at q_j = 0). A swapped role would walk
// the gaits with the wrong legs.
void checkRoles(const ConfigReader& r, const Model& model, const std::vector<Leg>& legs) {
  Data data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  auto hip = [&](const Leg& l) -> Eigen::Vector3d { return data.p_AB[model.joint_body[l.joints.front()]]; };
  auto fail = [&](const Leg& a, const Leg& b, const char* relation) {
    r.fail("legs", a.name + " is " + kRoleNames[static_cast<int>(a.role)] + " and " + b.name + " " +
                       kRoleNames[static_cast<int>(b.role)] + ", but " + a.name + "'s hip is not " + relation + " " +
                       b.name + "'s (base axes: x forward, y left): a role is wrong");
  };
  for (const Leg& a : legs)
    for (const Leg& b : legs)
      if (isFront(a.role) && !isFront(b.role) && !(hip(a).x() > hip(b).x())) fail(a, b, "ahead of");
  for (const Leg& a : legs)
    for (const Leg& b : legs)
      if (isLeft(a.role) && !isLeft(b.role) && isFront(a.role) == isFront(b.role) && !(hip(a).y() > hip(b).y()))
        fail(a, b, "left of");
}

// The config's gains over the scaled ones, each checked against a range no robot leaves.
void readGains(const ConfigReader& r, const YAML::Node& node, RobotGains& g) {
  r.onlyKeys(node, "gains",
             {"swing_height", "stand_up_time", "contact_force", "touch_down_speed", "touch_down_depth", "slip_speed",
              "base_kp", "base_kd", "orientation_kp", "orientation_kd", "swing_kp", "swing_kd", "friction"});
  auto number = [&](const char* key, double lo, double hi, double& out) {
    out = r.optional(node, key, "gains", out,
                     [&](const YAML::Node& v, const std::string& w) { return r.inRange(v, w, lo, hi); });
  };
  auto vector = [&](const char* key, double hi, Eigen::Vector3d& out) {
    out = r.optional(node, key, "gains", out, [&](const YAML::Node& v, const std::string& w) {
      const Eigen::Vector3d x = r.vector3(v, w);
      if (!(x.minCoeff() > 0.0 && x.maxCoeff() <= hi))
        r.fail(w, "each must be in (0, " + std::to_string(static_cast<int>(hi)) + "]");
      return x;
    });
  };
  number("swing_height", 0.005, 0.5, g.swing_height);
  number("stand_up_time", 0.2, 20.0, g.stand_up_time);
  number("contact_force", 0.1, 1e4, g.contact_force);
  number("touch_down_speed", 0.05, 10.0, g.touch_down_speed);
  number("touch_down_depth", 0.0, 1.0, g.touch_down_depth);
  number("slip_speed", 0.01, 10.0, g.slip_speed);
  vector("base_kp", 1e4, g.base_kp);
  vector("base_kd", 1e3, g.base_kd);
  vector("orientation_kp", 1e4, g.orientation_kp);
  vector("orientation_kd", 1e3, g.orientation_kd);
  number("swing_kp", 1.0, 1e5, g.swing_kp);
  number("swing_kd", 0.1, 1e3, g.swing_kd);
  number("friction", 0.05, 2.0, g.friction);
}

}  // namespace

RobotGains scaledGains(double leg_length, double mass) {
  const double s = leg_length / kReferenceLegLength;
  const double rs = std::sqrt(s);
  RobotGains g;
  g.swing_height *= s;
  g.stand_up_time *= rs;
  g.contact_force *= mass / kReferenceMass;
  g.touch_down_speed *= rs;
  g.touch_down_depth *= s;
  g.slip_speed *= rs;
  g.base_kp /= s;
  g.orientation_kp /= s;
  g.swing_kp /= s;
  g.base_kd /= rs;
  g.orientation_kd /= rs;
  g.swing_kd /= rs;
  return g;
}

std::string roleList() {
  std::string s;
  for (const char* n : kRoleNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

double rotorTurn(const MotorMapEntry& m) {
  const can::mit::ActuatorRanges* a = can::mit::findActuator(m.model);
  return 2.0 * M_PI / (a->gearbox * a->ratio);
}

Eigen::VectorXd Robot::nominalConfiguration() const {
  Eigen::VectorXd q = model.neutralConfiguration();
  q[2] = config.nominal_base_height;
  q.tail(model.nj) = config.nominal_joints;
  return q;
}

namespace {

// Joint angles given per leg in its joint order (`LF: [0.0, 0.6, -1.2]`), in q_j order; each
// angle must satisfy `inside` (named by `range` in the error).
Eigen::VectorXd legAngles(const ConfigReader& r, const YAML::Node& jp, const std::string& at, const RobotConfig& cfg,
                          const Model& model, const std::function<bool(int, double)>& inside, const char* range) {
  if (!jp.IsMap()) r.fail(at, "must map each leg name to its joint angles");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nj);
  for (const Leg& leg : cfg.legs) {
    const std::string where = at + "." + leg.name;
    const YAML::Node angles = jp[leg.name];
    if (!angles || !angles.IsSequence() || angles.size() != leg.joints.size()) {
      r.fail(where, "must list " + std::to_string(leg.joints.size()) + " joint angles");
    }
    for (std::size_t k = 0; k < leg.joints.size(); ++k) {
      const int j = leg.joints[k];
      const double a = r.finite(angles[k], where);
      if (!inside(j, a)) r.fail(where, "angle of '" + model.joint_names[j] + "' is outside " + range);
      q[j] = a;
    }
  }
  for (const auto& kv : jp) {
    const std::string name = kv.first.as<std::string>();
    if (std::none_of(cfg.legs.begin(), cfg.legs.end(), [&](const Leg& l) { return l.name == name; })) {
      r.fail(at, "'" + name + "' is not a leg");
    }
  }
  return q;
}

}  // namespace

Robot loadRobot(const std::string& config_path) {
  const ConfigReader r(config_path);
  const YAML::Node root = r.load("robot config");
  r.onlyKeys(root, "",
             {"name", "description", "urdf", "legs", "nominal_stance", "joint_limits", "motors", "imu", "gait_cycles",
              "gains", "calibration"});

  Robot robot;
  RobotConfig& cfg = robot.config;
  cfg.config_path = config_path;
  cfg.name = r.as<std::string>(r.require(root, "name", ""), "name");
  const std::filesystem::path urdf = r.as<std::string>(r.require(root, "urdf", ""), "urdf");
  cfg.urdf_path = (urdf.is_absolute() ? urdf : std::filesystem::path(config_path).parent_path() / urdf).string();
  if (!std::filesystem::is_regular_file(cfg.urdf_path)) r.fail("urdf", "no file '" + cfg.urdf_path + "'");

  // Legs, in role order, give the joint order: hip to foot, leg after leg.
  const YAML::Node legs = r.require(root, "legs", "");
  if (!legs.IsSequence() || legs.size() != kLegs)
    r.fail("legs", "must list the robot's " + std::to_string(kLegs) + " legs");
  std::vector<LegEntry> entries;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    LegEntry e;
    e.where = "legs[" + std::to_string(i) + "]";
    r.onlyKeys(legs[i], e.where, {"name", "role", "joints", "foot", "contact"});
    e.leg.name = r.as<std::string>(r.require(legs[i], "name", e.where), e.where + ".name");
    for (const LegEntry& other : entries) {
      if (other.leg.name == e.leg.name) r.fail(e.where, "leg name '" + e.leg.name + "' is used twice");
    }
    e.leg.role = parseRole(r, r.require(legs[i], "role", e.where), e.where + ".role");
    for (const LegEntry& other : entries) {
      if (other.leg.role == e.leg.role) {
        r.fail(e.where + ".role",
               std::string(kRoleNames[static_cast<int>(e.leg.role)]) + " is also leg " + other.leg.name + "'s role");
      }
    }
    const YAML::Node joints = r.require(legs[i], "joints", e.where);
    if (!joints.IsSequence() || joints.size() == 0) r.fail(e.where + ".joints", "must be a non-empty list");
    for (const auto& j : joints) e.joints.push_back(r.as<std::string>(j, e.where + ".joints"));
    e.leg.foot_link = r.as<std::string>(r.require(legs[i], "foot", e.where), e.where + ".foot");
    e.index = i;
    entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end(),
            [](const LegEntry& a, const LegEntry& b) { return a.leg.role < b.leg.role; });
  std::vector<std::string> joint_order;
  for (const LegEntry& e : entries) joint_order.insert(joint_order.end(), e.joints.begin(), e.joints.end());
  // The URDF's own faults name the URDF; the config is named too, since its legs give the order.
  try {
    robot.model = loadUrdfFile(cfg.urdf_path, joint_order);
  } catch (const InputError& e) {
    r.fail("urdf", e.what());
  }
  Model& model = robot.model;

  std::size_t next_joint = 0;
  for (LegEntry& e : entries) {
    Leg& leg = e.leg;
    const std::string where = "legs." + leg.name;
    for (std::size_t k = 0; k < e.joints.size(); ++k) leg.joints.push_back(static_cast<int>(next_joint++));
    leg.foot_frame = model.frameIndex(leg.foot_link);
    if (leg.foot_frame < 0) r.fail(where, "foot frame '" + leg.foot_link + "' is not a link of the URDF");
    // The leg's joints must all move the foot.
    const std::vector<int>& chain = model.support[model.frames[leg.foot_frame].body];
    for (int j : leg.joints) {
      if (std::find(chain.begin(), chain.end(), model.joint_body[j]) == chain.end()) {
        r.fail(where, "joint '" + model.joint_names[j] + "' does not move foot '" + leg.foot_link + "'");
      }
    }
    if (const YAML::Node contact = legs[e.index]["contact"])
      addConfiguredContact(r, model, e, contact, where + ".contact");
  }
  // Collisions are final now: the indices hold.
  for (LegEntry& e : entries) {
    Leg& leg = e.leg;
    const std::string where = "legs." + leg.name;
    leg.foot_collision = footCollision(r, model, leg, where);
    leg.foot_frame = footCentreFrame(model, leg, where);
    const double radius = model.collisions[leg.foot_collision].size.x();
    if (!cfg.legs.empty() && std::abs(radius - cfg.foot_radius) > 1e-9) {
      std::ostringstream msg;
      msg << "contact sphere of radius " << radius << " m, " << cfg.legs[0].name << "'s " << cfg.foot_radius
          << " m: the feet must have one radius";
      r.fail(where, msg.str());
    }
    cfg.foot_radius = radius;
    cfg.legs.push_back(leg);
  }
  checkRoles(r, model, cfg.legs);

  // Joint limits: the controller's, never wider than the URDF's.
  const std::vector<YAML::Node> lim = perJoint(r, r.require(root, "joint_limits", ""), "joint_limits", model);
  for (int k = 0; k < model.nj; ++k) {
    const std::string where = "joint_limits." + model.joint_names[k];
    r.onlyKeys(lim[k], where, {"position", "velocity", "effort"});
    const YAML::Node pos = r.require(lim[k], "position", where);
    if (!pos.IsSequence() || pos.size() != 2) r.fail(where + ".position", "must be [min, max]");
    JointLimits jl;
    jl.q_min = r.finite(pos[0], where + ".position");
    jl.q_max = r.finite(pos[1], where + ".position");
    jl.velocity = r.positive(r.require(lim[k], "velocity", where), where + ".velocity");
    jl.effort = r.positive(r.require(lim[k], "effort", where), where + ".effort");
    const JointLimits& u = model.limits[k];
    if (!(jl.q_min < jl.q_max)) r.fail(where + ".position", "min must be below max");
    if (jl.q_min < u.q_min - 1e-12 || jl.q_max > u.q_max + 1e-12) {
      std::ostringstream s;
      s << "[" << jl.q_min << ", " << jl.q_max << "] is outside the URDF's [" << u.q_min << ", " << u.q_max << "]";
      r.fail(where + ".position", s.str());
    }
    if (jl.velocity > u.velocity + 1e-12) r.fail(where + ".velocity", "exceeds the URDF's limit");
    if (jl.effort > u.effort + 1e-12) r.fail(where + ".effort", "exceeds the URDF's limit");
    cfg.joint_limits.push_back(jl);
  }

  // Nominal stance.
  const YAML::Node stance = r.require(root, "nominal_stance", "");
  r.onlyKeys(stance, "nominal_stance", {"base_height", "joint_positions"});
  // A quadruped stands between a few centimetres and a couple of metres tall.
  cfg.nominal_base_height =
      r.inRange(r.require(stance, "base_height", "nominal_stance"), "nominal_stance.base_height", 0.02, 3.0);
  cfg.nominal_joints = legAngles(r, r.require(stance, "joint_positions", "nominal_stance"),
                                 "nominal_stance.joint_positions", cfg, model, [&](int j, double a) {
                                   return a >= cfg.joint_limits[j].q_min && a <= cfg.joint_limits[j].q_max;
                                 }, "its joint limits");

  // The stance and the height must agree: at the nominal configuration every sole is on level
  // ground under the base. A sign slip in a knee angle (a knees-in leg given a knees-back angle)
  // shows here, not as a robot that stands on three legs.
  {
    Data data(model);
    forwardKinematics(model, data, robot.nominalConfiguration());
    for (const Leg& leg : cfg.legs) {
      const double sole = contactPoint(cfg, data.p_WF[leg.foot_frame]).z();
      if (std::abs(sole) > kStanceSoleTolerance) {
        std::ostringstream e;
        e.precision(3);
        e << leg.name << "'s sole is " << 100.0 * sole << " cm " << (sole > 0 ? "above" : "below")
          << " the ground at base_height " << cfg.nominal_base_height
          << " m: the stance's joint angles and base height disagree";
        r.fail("nominal_stance", e.str());
      }
    }
  }

  // Motor map.
  const std::vector<YAML::Node> mot = perJoint(r, r.require(root, "motors", ""), "motors", model);
  std::set<std::pair<int, int>> used;
  std::map<int, std::pair<can::mit::Protocol, int>> bus_protocol;  // bus → its protocol, and the joint that set it
  auto protocolName = [](can::mit::Protocol p) {
    return std::string(p == can::mit::Protocol::kOdrive ? "ODrive CANSimple" : "MIT mode");
  };
  auto jointName = [&](int j) { return model.joint_names[static_cast<std::size_t>(j)]; };
  for (int k = 0; k < model.nj; ++k) {
    const std::string where = "motors." + model.joint_names[k];
    r.onlyKeys(mot[k], where, {"bus", "id", "model", "direction", "zero_offset"});
    MotorMapEntry m;
    m.bus = r.as<int>(r.require(mot[k], "bus", where), where + ".bus");
    m.id = r.as<int>(r.require(mot[k], "id", where), where + ".id");
    m.model = r.as<std::string>(r.require(mot[k], "model", where), where + ".model");
    m.direction = r.as<int>(r.require(mot[k], "direction", where), where + ".direction");
    m.zero_offset = mot[k]["zero_offset"] ? r.finite(mot[k]["zero_offset"], where + ".zero_offset") : 0.0;
    if (m.bus < 0 || m.bus > 15) r.fail(where + ".bus", "must be 0..15");
    // MIT-mode replies carry the id in one byte; ids stay inside the 11-bit range below 0x80.
    if (m.id < 1 || m.id > 127) r.fail(where + ".id", "must be 1..127");
    const can::mit::ActuatorRanges* a = can::mit::findActuator(m.model);
    if (a == nullptr) {
      std::string known;
      for (const auto& t : can::mit::actuatorTable()) known += (known.empty() ? "" : ", ") + std::string(t.model);
      r.fail(where + ".model", "unknown actuator model '" + m.model + "' (known: " + known + ")");
    }
    if (m.direction != 1 && m.direction != -1) r.fail(where + ".direction", "must be 1 or -1");
    // The joint's range must be representable motor side: the codec clamps positions into the
    // actuator's range, so a zero offset that pushes it out would make the encoder read a wrong
    // angle at the end of the range (and a wild one, 20 rad, everywhere).
    const JointLimits& jl = cfg.joint_limits[static_cast<std::size_t>(k)];
    const double lo = std::min(m.direction * jl.q_min, m.direction * jl.q_max) + m.zero_offset;
    const double hi = std::max(m.direction * jl.q_min, m.direction * jl.q_max) + m.zero_offset;
    if (lo < a->p.min || hi > a->p.max) {
      std::ostringstream e;
      e << m.zero_offset << " puts the joint's range at [" << lo << ", " << hi << "] rad motor side, outside "
        << m.model << "'s [" << a->p.min << ", " << a->p.max << "]";
      r.fail(where + ".zero_offset", e.str());
    }
    if (a->protocol == can::mit::Protocol::kOdrive && m.id > can::odrive::kMaxNode) {
      r.fail(where + ".id", "an ODrive's node id is 1.." + std::to_string(can::odrive::kMaxNode) +
                                " (CANSimple has 6 bits for it, and 63 means unaddressed)");
    }
    // MIT replies go to id 0 with the motor id in byte 0; CANSimple's ids are node << 5 | command:
    // the two would read each other's frames as their own.
    const auto [it, fresh] = bus_protocol.insert({m.bus, {a->protocol, k}});
    if (!fresh && it->second.first != a->protocol) {
      r.fail(where + ".model", "bus " + std::to_string(m.bus) + " carries " + protocolName(it->second.first) + " (" +
                                   jointName(it->second.second) + ") and this joint's " + protocolName(a->protocol) +
                                   ": one protocol per bus");
    }
    if (!used.insert({m.bus, m.id}).second) {
      r.fail(where, "bus " + std::to_string(m.bus) + " id " + std::to_string(m.id) + " is used by another joint");
    }
    cfg.motors.push_back(m);
  }

  if (const YAML::Node imu = root["imu"]) {
    r.onlyKeys(imu, "imu", {"bus"});
    cfg.imu_bus = r.as<int>(r.require(imu, "bus", "imu"), "imu.bus");
    if (cfg.imu_bus < 0 || cfg.imu_bus > 15) r.fail("imu.bus", "must be 0..15");
  }
  // Its three frames a period on a leg's bus put that bus over budget at any usual rate, and
  // every tool must refuse the same configuration: the IMU has a bus of its own.
  for (int k = 0; k < model.nj; ++k)
    if (cfg.motors[static_cast<std::size_t>(k)].bus == cfg.imu_bus)
      r.fail("imu.bus", "bus " + std::to_string(cfg.imu_bus) + " carries the motor of " + model.joint_names[k] +
                            "; the IMU needs a bus of its own");

  // The calibration posture. Its tolerance must be below half of each joint's rotor turn: the
  // reading's whole turns are told from the posture, and a posture that may be half a turn off
  // cannot tell them.
  if (const YAML::Node c = root["calibration"]) {
    r.onlyKeys(c, "calibration", {"joint_positions", "tolerance"});
    cfg.calibration.joints = legAngles(r, r.require(c, "joint_positions", "calibration"),
                                       "calibration.joint_positions", cfg, model, [&](int j, double a) {
                                         return a >= model.limits[j].q_min && a <= model.limits[j].q_max;
                                       }, "its stops (the URDF's limits)");
    cfg.calibration.tolerance = r.inRange(r.require(c, "tolerance", "calibration"), "calibration.tolerance", 0.0, 1.0);
    for (int k = 0; k < model.nj; ++k) {
      const double turn = rotorTurn(cfg.motors[static_cast<std::size_t>(k)]);
      if (cfg.calibration.tolerance >= 0.5 * turn) {
        std::ostringstream e;
        e << cfg.calibration.tolerance << " rad is not below half of " << model.joint_names[k]
          << "'s rotor turn (" << turn << " rad at the joint): the posture could not tell its whole turns";
        r.fail("calibration.tolerance", e.str());
      }
    }
  }

  // Gait names are checked against the gait library where it is loaded.
  if (const YAML::Node cycles = root["gait_cycles"]) {
    if (!cycles.IsMap()) r.fail("gait_cycles", "must map gait names to cycle durations, s");
    for (const auto& kv : cycles) {
      const std::string name = kv.first.as<std::string>();
      cfg.gait_cycles.emplace_back(name, r.inRange(kv.second, "gait_cycles." + name, 0.1, 10.0));
    }
  }
  double leg_length = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) leg_length = std::max(leg_length, legFold(robot, leg).length);
  cfg.gains = scaledGains(leg_length, model.total_mass);
  if (const YAML::Node gains = root["gains"]) readGains(r, gains, cfg.gains);
  return robot;
}

}  // namespace pronk::model
