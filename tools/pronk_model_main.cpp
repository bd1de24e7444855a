// pronk-model: loads a robot config and prints its floating-base model at a state, as JSON,
// or a human-readable summary. For checking a new URDF before it goes near a robot.
#include "tools/cli.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/json_writer.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/configuration.hpp"
#include "core/model/robot_config.hpp"
#include "core/runtime/bus_load.hpp"

namespace {

using pronk::model::Robot;

constexpr const char* kConventions = R"(
State conventions (docs/conventions.md):
  q = [x y z  qx qy qz qw  q_1 .. q_nj]        (7 + nj numbers)
      base position in the world (m), base orientation as a unit quaternion (Hamilton,
      x y z w), joint angles (rad) in the config's joint order (legs in order, hip to foot).
  u = [vx vy vz  wx wy wz  qd_1 .. qd_nj]      (6 + nj numbers)
      base linear velocity in WORLD axes (m/s), base angular velocity in BASE axes (rad/s),
      joint rates (rad/s).
  Numbers are separated by spaces or commas. Defaults: q = nominal stance, u = 0.

Output (JSON): total_mass, com, M (nu x nu), h (= M u_dot + h is the inverse dynamics),
gravity (the gravity part of h), and per foot: position (world), jacobian (3 x nu, world axes,
p_dot = J u) and jdot_u (p_ddot = J u_dot + jdot_u).
)";

Eigen::VectorXd parseNumbers(const std::string& text, const std::string& what) {
  std::string s = text;
  for (char& c : s) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(s);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') {
      throw pronk::InputError(what, "'" + token + "' is not a number");
    }
    v.push_back(x);
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void printJson(const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
  using namespace pronk::model;
  const Model& model = robot.model;
  Data data(model);
  computeAll(model, data, q, u);
  pronk::JsonWriter j(std::cout);
  j.beginObject();
  j.field("robot", robot.config.name).field("nq", model.nq).field("nu", model.nu);
  j.field("joint_names", model.joint_names);
  j.field("q", q).field("u", u);
  j.field("total_mass", model.total_mass).field("com", data.p_WCoM);
  j.field("M", data.M).field("h", data.h).field("gravity", data.g);
  j.key("feet").beginArray();
  Eigen::MatrixXd J(3, model.nu);
  for (const Leg& leg : robot.config.legs) {
    frameTranslationJacobian(model, data, leg.foot_frame, J);
    j.beginObject();
    j.field("leg", leg.name).field("role", kRoleNames[static_cast<int>(leg.role)]);
    j.field("frame", model.frames[leg.foot_frame].name);
    j.field("position", data.p_WF[leg.foot_frame]);
    j.field("jacobian", J);
    j.field("jdot_u", frameDrift(model, data, leg.foot_frame).head<3>());
    j.endObject();
  }
  j.endArray();
  j.endObject();
  std::cout << '\n';
}

void printSummary(const Robot& robot) {
  using namespace pronk::model;
  const Model& model = robot.model;
  const RobotConfig& cfg = robot.config;
  Data data(model);
  const Eigen::VectorXd q = robot.nominalConfiguration();
  crba(model, data, q);
  std::printf("robot        %s  (%s)\n", cfg.name.c_str(), cfg.urdf_path.c_str());
  std::printf("total mass   %.3f kg over %d bodies, %d joints (nq %d, nu %d)\n", model.total_mass, model.nbodies(),
              model.nj, model.nq, model.nu);
  std::printf("base         %s, %.3f kg\n", model.body_names[0].c_str(), model.inertia[0].mass);
  std::printf("nominal      base height %.3f m, CoM at (%.3f, %.3f, %.3f) m\n", cfg.nominal_base_height,
              data.p_WCoM.x(), data.p_WCoM.y(), data.p_WCoM.z());
  const RobotGains& g = cfg.gains;
  std::printf("gains        swing height %.3f m, stand-up %.2f s, contact %.1f N, friction %.2f\n", g.swing_height,
              g.stand_up_time, g.contact_force, g.friction);
  std::printf("             touch-down search %.2f m/s to %.3f m below the foothold, slip above %.2f m/s\n",
              g.touch_down_speed, g.touch_down_depth, g.slip_speed);
  std::printf(
      "             base kp (%.0f %.0f %.0f) kd (%.1f %.1f %.1f), orientation kp (%.0f %.0f %.0f) kd (%.1f %.1f "
      "%.1f), swing kp %.0f kd %.1f\n",
      g.base_kp.x(), g.base_kp.y(), g.base_kp.z(), g.base_kd.x(), g.base_kd.y(), g.base_kd.z(), g.orientation_kp.x(),
      g.orientation_kp.y(), g.orientation_kp.z(), g.orientation_kd.x(), g.orientation_kd.y(), g.orientation_kd.z(),
      g.swing_kp, g.swing_kd);
  std::printf("loading      %s\n", model.load_report.empty() ? "the URDF as it is" : "changed:");
  for (const std::string& line : model.load_report) std::printf("  %s\n", line.c_str());
  std::printf("\n%-4s %-8s %8s %16s %7s %7s   %-4s %-3s %-18s %4s\n", "leg", "joint", "q0", "limits [rad]", "rad/s",
              "N·m", "bus", "id", "motor", "dir");
  for (const Leg& leg : cfg.legs) {
    for (int k : leg.joints) {
      const JointLimits& l = cfg.joint_limits[k];
      const MotorMapEntry& m = cfg.motors[k];
      std::printf("%-4s %-8s %8.3f  [%6.2f, %5.2f] %7.1f %7.1f   %-4d %-3d %-18s %+4d\n", leg.name.c_str(),
                  model.joint_names[k].c_str(), cfg.nominal_joints[k], l.q_min, l.q_max, l.velocity, l.effort, m.bus,
                  m.id, m.model.c_str(), m.direction);
    }
  }
  std::printf("\nfeet at the nominal stance (contact spheres of radius %.3f m; the frame at their centres):\n",
              cfg.foot_radius);
  for (const Leg& leg : cfg.legs) {
    const Eigen::Vector3d& p = data.p_WF[leg.foot_frame];
    std::printf("  %-4s %-11s %-10s (%7.3f, %7.3f, %7.3f) m, sole %+.4f m above ground\n", leg.name.c_str(),
                kRoleNames[static_cast<int>(leg.role)], model.frames[leg.foot_frame].name.c_str(), p.x(), p.y(), p.z(),
                contactPoint(cfg, p).z());
  }
  const pronk::runtime::BusBudget budget = pronk::runtime::busBudget(cfg, 1000.0);
  std::printf("\nCAN load at 1 kHz (worst case, 1 Mbit/s; IMU on bus %d):", cfg.imu_bus);
  for (const auto& l : budget.loads) std::printf("  bus %d %.1f %%", l.bus, 100.0 * l.utilization);
  std::printf("%s\n", budget.ok ? "" : ("\n  OVER BUDGET: " + budget.message).c_str());
  const double weight = model.total_mass * -model.gravity_W.z();
  std::printf("\nweight %.1f N (h_z at rest %.1f N), %.1f N per foot in four-leg stance\n", weight, data.g[2],
              weight / static_cast<double>(cfg.legs.size()));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Loads a robot config (YAML beside its URDF) and prints the floating-base model: mass, "
      "CoM, M, h, gravity and the feet's positions, Jacobians and Jdot*u, as JSON."};
  app.footer(kConventions);
  std::string robot_path;
  std::string q_text;
  std::string u_text;
  bool summary = false;
  app.add_option("robot", robot_path, "robot config, e.g. config/robots/a30.yaml")->required();
  app.add_option("--q", q_text, "configuration q (7 + nj numbers); default: nominal stance");
  app.add_option("--u", u_text, "generalized velocity u (6 + nj numbers); default: zero");
  app.add_flag("--summary", summary, "print a human-readable summary instead of JSON");
  PRONK_CLI_PARSE(app, argc, argv);

  try {
    const Robot robot = pronk::model::loadRobot(robot_path);
    if (summary) {
      printSummary(robot);
      return 0;
    }
    const auto& model = robot.model;
    const Eigen::VectorXd q = q_text.empty() ? robot.nominalConfiguration() : parseNumbers(q_text, "--q");
    const std::string q_problem = pronk::model::checkConfiguration(model, q);
    if (!q_problem.empty()) throw pronk::InputError("--q", q_problem);
    const Eigen::VectorXd u = u_text.empty() ? Eigen::VectorXd::Zero(model.nu) : parseNumbers(u_text, "--u");
    if (u.size() != model.nu) {
      throw pronk::InputError("--u", "has " + std::to_string(u.size()) + " numbers, the model needs " +
                                         std::to_string(model.nu) + " (6 base, " + std::to_string(model.nj) +
                                         " joints)");
    }
    if (!u.allFinite()) throw pronk::InputError("--u", "has a NaN or infinite entry");
    printJson(robot, q, u);
  } catch (const pronk::InputError& e) {
    std::fprintf(stderr, "pronk-model: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-model: %s: %s\n", robot_path.c_str(), e.what());
    return 2;
  }
  return 0;
}
