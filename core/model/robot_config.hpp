// A robot: its URDF model plus the YAML config beside it (legs, joint order, foot frames,
// nominal stance, the controller's joint limits and the motor map). The schema is documented
// in config/robots/README.md; every error names the file and the key.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/model/model.hpp"

namespace pronk::model {

// A quadruped: four legs of three joints. Code that means "every leg" says kLegs, never 4.
inline constexpr int kLegs = 4;
inline constexpr int kJoints = 3 * kLegs;

// One zero vector per leg. Eigen's fixed-size vectors start uninitialized, and so does `{}` on an
// array of them.
inline std::array<Eigen::Vector3d, kLegs> zeroPerLeg() {
  std::array<Eigen::Vector3d, kLegs> a;
  a.fill(Eigen::Vector3d::Zero());
  return a;
}

// What a leg is to the gaits and the planner, whatever its maker calls it. Legs are stored in
// this order, so leg k of any per-leg array is the leg of role k.
enum class LegRole { kFrontLeft, kFrontRight, kHindLeft, kHindRight };
inline constexpr std::array<const char*, kLegs> kRoleNames{"front_left", "front_right", "hind_left", "hind_right"};
// Two letters for tables and plots: side, then end (the ANYmal convention).
inline constexpr std::array<const char*, kLegs> kRoleLabels{"LF", "RF", "LH", "RH"};
// "front_left, front_right, hind_left, hind_right", for messages.
std::string roleList();
inline bool isFront(LegRole r) {
  return r == LegRole::kFrontLeft || r == LegRole::kFrontRight;
}
inline bool isLeft(LegRole r) {
  return r == LegRole::kFrontLeft || r == LegRole::kHindLeft;
}

struct Leg {
  std::string name;  // the maker's
  LegRole role = LegRole::kFrontLeft;
  std::vector<int> joints;  // indices into q_j, hip to foot
  std::string foot_link;    // the URDF link the config names as the foot
  // The centre of the foot's contact sphere: the link's own frame when the sphere sits at its
  // origin, else a frame the config loader adds at the sphere's centre.
  int foot_frame = -1;
  int foot_collision = -1;  // the contact sphere, an index into Model::collisions
};

// Where a joint's motor sits on the CAN side, and how its angle maps to the joint's.
// joint angle = direction · (motor angle − zero_offset).
struct MotorMapEntry {
  int bus = 0;        // logical bus index, mapped to an interface (vcan0, can0, …) at run time
  int id = 1;         // CAN node id of the driver
  std::string model;  // actuator model, names a range table of the MIT-mode codec
  int direction = 1;  // +1 or −1
  double zero_offset = 0.0;

  double jointAngle(double motor) const { return direction * (motor - zero_offset); }
  double motorAngle(double joint) const { return direction * joint + zero_offset; }
};

// One whole rotor turn at the joint, rad: 2π / (gearbox · r). A single-turn rotor encoder knows
// the joint's angle at power-up only to within this.
double rotorTurn(const MotorMapEntry& m);

// The posture `pronk-bringup calibrate` takes the zero offsets in: a jig, or folded on the stops.
struct CalibrationPosture {
  Eigen::VectorXd joints;  // q_j order; empty: the config defines none
  double tolerance = 0.0;  // rad: how closely the posture holds every joint (a jig's fit, a stop's give)
  bool defined() const { return joints.size() > 0; }
};

// Per-robot tuning: what differs between a 9 kg and a 30 kg robot. Every key of a config's
// `gains:` is optional; a missing one is scaledGains' (config/robots/README.md gives the rule).
struct RobotGains {
  double swing_height = 0.08;   // m, of the feet's swing above their touch-down height
  double stand_up_time = 2.0;   // s, lying to the nominal stance
  double contact_force = 30.0;  // N of estimated normal force above which a foot is in contact
  // A foot the plan puts down that has not reached the ground goes on down this fast, at most
  // this far below its planned foothold, before it is loaded (planning::PlanTracker); depth 0
  // loads it where the plan has it.
  double touch_down_speed = 2.0;  // m/s
  double touch_down_depth = 0.2;  // m: off 14 cm the a30's foot ran 2 cm behind its search and used up 0.15
  // A loaded stance foot moving along the ground faster than this slides (estimation::SlipDetector):
  // the WBC's friction pyramids are lowered.
  double slip_speed = 0.2;  // m/s
  // The WBC's task gains: base position and orientation in the control frame (1/s², 1/s), swing
  // feet (1/s², 1/s), and the friction coefficient of its force pyramid.
  Eigen::Vector3d base_kp{100.0, 100.0, 150.0};
  Eigen::Vector3d base_kd{20.0, 20.0, 25.0};
  Eigen::Vector3d orientation_kp{150.0, 150.0, 80.0};
  Eigen::Vector3d orientation_kd{25.0, 25.0, 18.0};
  double swing_kp = 600.0;
  double swing_kd = 50.0;
  double friction = 0.6;
};
// The a30's tuning (RobotGains' defaults) scaled to a robot of this leg length (hip pitch joint
// to foot centre, straight) and mass: lengths with the leg, stiffnesses (1/s²) as g/l, damping
// (1/s) as √(g/l), times as √(l/g), forces with the weight. Gives the a30's for the a30.
inline constexpr double kReferenceLegLength = 0.55;  // m, the a30's
inline constexpr double kReferenceMass = 30.0;       // kg, the a30's
RobotGains scaledGains(double leg_length, double mass);

struct RobotConfig {
  std::string name;
  std::string config_path;
  std::string urdf_path;     // resolved against the config's folder
  std::vector<Leg> legs;     // kLegs of them, in LegRole order
  double foot_radius = 0.0;  // of the contact spheres: the URDF's, or the config's `contact`
  double nominal_base_height = 0.0;
  Eigen::VectorXd nominal_joints;         // q_j order
  std::vector<JointLimits> joint_limits;  // q_j order; inside the URDF's limits
  std::vector<MotorMapEntry> motors;      // q_j order
  int imu_bus = 4;                        // the IMU's bus: its own, a leg bus has no room at 1 kHz
  // Gait cycles of this robot in place of the gait library's (name, s): a small robot's legs
  // need a faster cycle for the same speed. Applied by planning::loadGaits(path, config).
  std::vector<std::pair<std::string, double>> gait_cycles;
  RobotGains gains;
  CalibrationPosture calibration;
};

// A foot frame is the centre of the foot's contact sphere; the point that touches level ground is
// the sphere's bottom. The one place that converts between the two.
inline Eigen::Vector3d contactPoint(const RobotConfig& config, const Eigen::Vector3d& p_WF) {
  return p_WF - Eigen::Vector3d(0, 0, config.foot_radius);
}
inline Eigen::Vector3d footCentre(const RobotConfig& config, const Eigen::Vector3d& p_contact) {
  return p_contact + Eigen::Vector3d(0, 0, config.foot_radius);
}
// Velocity of the centre of a foot that turns at w_WF and rolls on level ground without slipping.
inline Eigen::Vector3d rollingCentreVelocity(const RobotConfig& config, const Eigen::Vector3d& w_WF) {
  return w_WF.cross(Eigen::Vector3d(0, 0, config.foot_radius));
}
// The height of the foot centres above level ground they stand on.
inline double footCentreHeight(const RobotConfig& config) {
  return config.foot_radius;
}

// How far a sole of the nominal stance may be from level ground, m.
inline constexpr double kStanceSoleTolerance = 0.01;

struct Robot {
  RobotConfig config;
  Model model;
  // q of the nominal stance: base at the nominal height, level, joints at their nominal angles.
  Eigen::VectorXd nominalConfiguration() const;
};

Robot loadRobot(const std::string& config_path);

}  // namespace pronk::model
