// Floating-base rigid-body model of a legged robot (docs/method.md §1, docs/conventions.md).
//
// Conventions, written down once for the whole project:
//   q = [p_WB (x y z) in world W, q_WB (x y z w, Hamilton, Eigen coeffs() order), q_j]
//       nq = 7 + nj; q_j in the model's joint order (the robot config's joint order).
//   u = [v_B (linear velocity of the base origin, world coordinates),
//        ω_WB (angular velocity of the base, base coordinates), q̇_j]
//       nu = 6 + nj.
//   Spatial vectors are [linear; angular] (6×1). World is z-up, gravity (0, 0, −9.81).
//   Names follow Drake: R_WB is the orientation of frame B in W, p_WF the position of F in W.
//
// The Model is immutable once built; all evaluation state lives in Data (model/data.hpp),
// allocated once, so evaluating a Model allocates nothing.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace pronk::model {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

enum class JointType { kRevolute, kPrismatic };

// Mass properties of a rigid body in the frame of that body.
struct Inertia {
  double mass = 0.0;
  Eigen::Vector3d p_BC = Eigen::Vector3d::Zero();  // centre of mass
  Eigen::Matrix3d I_C = Eigen::Matrix3d::Zero();   // rotational inertia about the CoM
};

// An operational frame rigidly attached to a body: every URDF link is one (links that were
// merged through fixed joints keep their frame).
struct Frame {
  std::string name;
  int body = 0;
  Eigen::Matrix3d R_BF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BF = Eigen::Vector3d::Zero();
};

// A primitive collision shape of the URDF, attached to a body. A mesh is kept as its bounding
// box in its own frame (model/mesh_bounds.hpp), `mesh` naming the file; one that cannot be read
// is left out (Model::load_report says which and why).
struct Collision {
  enum class Shape { kSphere, kBox, kCylinder };
  std::string link;
  int body = 0;
  Shape shape = Shape::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // sphere (r, 0, 0); box (x, y, z);
                                                   // cylinder along z (r, length, 0)
  Eigen::Matrix3d R_BG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BG = Eigen::Vector3d::Zero();
  std::string mesh;  // the mesh file this box stands for; empty for the URDF's own primitives
};

struct JointLimits {
  double q_min = -std::numeric_limits<double>::infinity();
  double q_max = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

// Body 0 is the floating base. Bodies are stored in tree order (parent[i] < i); body i > 0 is
// moved by one 1-DoF joint whose coordinate sits at q[7 + joint_index[i]], u[6 + joint_index[i]].
struct Model {
  std::string name;
  int nj = 0;
  int nq = 7;
  int nu = 6;
  double total_mass = 0.0;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};

  // Per body (size nj + 1; entry 0 is the base and has no joint).
  std::vector<std::string> body_names;
  std::vector<int> parent;
  std::vector<int> joint_index;  // index into q_j / q̇_j; -1 for the base
  std::vector<JointType> joint_type;
  std::vector<Eigen::Vector3d> axis_J;  // unit joint axis in the joint (= child) frame
  std::vector<Eigen::Matrix3d> R_PJ;    // joint frame in parent body frame at q = 0
  std::vector<Eigen::Vector3d> p_PJ;
  std::vector<Inertia> inertia;           // merged over fixed joints
  std::vector<std::vector<int>> support;  // bodies from this one up to (not incl.) the base

  // Per joint, in q_j order.
  std::vector<std::string> joint_names;
  std::vector<int> joint_body;  // body moved by joint k
  std::vector<JointLimits> limits;

  std::vector<Frame> frames;
  std::vector<Collision> collisions;
  int skipped_mesh_collisions = 0;
  // What loading changed, one line each: links treated as massless, inertias repaired, collision
  // shapes left out (urdf_loader.hpp gives the rules).
  std::vector<std::string> load_report;

  int nbodies() const { return static_cast<int>(parent.size()); }
  // Index of a frame or joint by name, or -1.
  int frameIndex(std::string_view frame_name) const;
  int jointIndex(std::string_view joint_name) const;
  // The configuration with the base at the origin, identity orientation, q_j = 0.
  Eigen::VectorXd neutralConfiguration() const;
};

}  // namespace pronk::model
