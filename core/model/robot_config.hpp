// A robot: its URDF model plus the YAML config beside it (legs, joint order, foot frames,
// nominal stance, the controller's joint limits and the motor map). The schema is documented
// in config/robots/README.md; every error names the file and the key.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/model/model.hpp"

namespace pronk::model {

struct Leg {
  std::string name;
  std::vector<int> joints;  // indices into q_j, hip to foot
  int foot_frame = -1;
};

// Where a joint's motor sits on the CAN side, and how its angle maps to the joint's.
// joint angle = direction · (motor angle − zero_offset).
struct MotorMapEntry {
  int bus = 0;        // logical bus index, mapped to an interface (vcan0, can0, …) at run time
  int id = 1;         // CAN node id of the driver
  std::string model;  // actuator model, names a range table of the MIT-mode codec
  int direction = 1;  // +1 or −1
  double zero_offset = 0.0;
};

struct RobotConfig {
  std::string name;
  std::string config_path;
  std::string urdf_path;  // resolved against the config's folder
  std::vector<Leg> legs;
  double foot_radius = 0.0;  // from the URDF's foot spheres
  double nominal_base_height = 0.0;
  Eigen::VectorXd nominal_joints;         // q_j order
  std::vector<JointLimits> joint_limits;  // q_j order; inside the URDF's limits
  std::vector<MotorMapEntry> motors;      // q_j order
  int imu_bus = 4;                        // the IMU's bus: its own, a leg bus has no room at 1 kHz
  // Gait cycles of this robot in place of the gait library's (name, s): a small robot's legs
  // need a faster cycle for the same speed. Applied by planning::loadGaits(path, config).
  std::vector<std::pair<std::string, double>> gait_cycles;
};

struct Robot {
  RobotConfig config;
  Model model;
  // q of the nominal stance: base at the nominal height, level, joints at their nominal angles.
  Eigen::VectorXd nominalConfiguration() const;
};

Robot loadRobot(const std::string& config_path);

// Worst-case load of every bus (motor commands, replies of reply_bytes, the IMU's three frames)
// at a control rate, against `limit` of a 1 Mbit/s bitrate; result.ok false = refuse to run.
struct BusBudget {
  struct Load {
    int bus;
    double utilization;
  };
  std::vector<Load> loads;
  bool ok = true;
  std::string message;
};
BusBudget busBudget(const RobotConfig& config, double rate_hz, int reply_bytes = 6, double limit = 0.8);

}  // namespace pronk::model
