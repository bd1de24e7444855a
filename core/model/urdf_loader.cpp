#include "core/model/urdf_loader.hpp"
#include "core/model/urdf_numbers.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"
#include "core/model/mesh_bounds.hpp"

namespace pronk::model {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Collects urdfdom's console messages so they end up in our one error instead of on stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

Matrix3d toRotation(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}
Vector3d toVector(const urdf::Vector3& v) {
  return {v.x, v.y, v.z};
}

// Mass properties of a body accumulated about the body origin, in body axes.
struct BodyMass {
  double m = 0.0;
  Vector3d h = Vector3d::Zero();
  Matrix3d I_O = Matrix3d::Zero();
};

class Builder {
 public:
  Builder(std::string_view source, Model& model) : source_(source), model_(model) {}

  void fail(const std::string& what) const { throw InputError(source_, what); }

  void addBody(const std::string& name, int parent, const urdf::Joint* joint, const Matrix3d& R_PJ,
               const Vector3d& p_PJ) {
    model_.body_names.push_back(name);
    model_.parent.push_back(parent);
    model_.R_PJ.push_back(R_PJ);
    model_.p_PJ.push_back(p_PJ);
    mass_.emplace_back();
    if (joint == nullptr) {
      model_.joint_type.push_back(JointType::kRevolute);
      model_.axis_J.push_back(Vector3d::Zero());
      joint_names_.emplace_back();
      limits_.emplace_back();
      return;
    }
    const Vector3d axis = toVector(joint->axis);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      fail("joint '" + joint->name + "' has a zero or invalid axis");
    }
    model_.axis_J.push_back(axis.normalized());
    model_.joint_type.push_back(joint->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute);
    JointLimits lim;
    if (joint->limits) {
      const auto& l = *joint->limits;
      if (joint->type != urdf::Joint::CONTINUOUS) {
        lim.q_min = l.lower;
        lim.q_max = l.upper;
        if (!(l.lower <= l.upper)) {
          fail("joint '" + joint->name + "' has lower limit above upper limit");
        }
      }
      if (l.velocity > 0.0) lim.velocity = l.velocity;
      if (l.effort > 0.0) lim.effort = l.effort;
    }
    joint_names_.push_back(joint->name);
    limits_.push_back(lim);
  }

  // Inertias are judged once the whole robot's mass is known (what is negligible is relative).
  void addLinkInertia(const urdf::Link& link, int body, const Matrix3d& R_BL, const Vector3d& p_BL) {
    if (link.inertial) inertials_.push_back({&link, body, R_BL, p_BL});
  }

  // The rules of urdf_loader.hpp, every link judged before any fault is raised.
  void addInertias() {
    double robot_mass = 0.0;
    for (const PendingInertial& p : inertials_)
      if (std::isfinite(p.link->inertial->mass) && p.link->inertial->mass > 0.0) robot_mass += p.link->inertial->mass;
    std::vector<std::string> faults;
    for (const PendingInertial& p : inertials_) {
      const urdf::Inertial& in = *p.link->inertial;
      const std::string where = "link '" + p.link->name + "': ";
      Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!std::isfinite(in.mass) || in.mass < 0.0) {
        faults.push_back(where + "mass must be finite and >= 0");
        continue;
      }
      if (!I.allFinite()) {
        faults.push_back(where + "inertia is not finite");
        continue;
      }
      if (in.mass < kNegligibleMassFraction * robot_mass) {
        if (in.mass > 0.0 || I.cwiseAbs().maxCoeff() > 0.0) {
          std::ostringstream s;
          s << where << in.mass << " kg, below " << 100 * kNegligibleMassFraction << " % of the robot's " << robot_mass
            << " kg: treated as massless";
          model_.load_report.push_back(s.str());
        }
        continue;
      }
      std::string problem;
      if (!physical(I, where, in.mass <= kLightLinkFraction * robot_mass ? in.mass / robot_mass : -1.0, problem)) {
        faults.push_back(problem);
        continue;
      }
      if (!problem.empty()) model_.load_report.push_back(problem);
      const Matrix3d R_BI = p.R_BL * toRotation(in.origin.rotation);
      const Vector3d c = p.p_BL + p.R_BL * toVector(in.origin.position);
      BodyMass& bm = mass_[p.body];
      bm.m += in.mass;
      bm.h += in.mass * c;
      bm.I_O += R_BI * I * R_BI.transpose() + in.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
    }
    if (faults.empty()) return;
    std::string all = std::to_string(faults.size()) + (faults.size() == 1 ? " link" : " links") +
                      " with mass properties no physical body has:";
    for (const std::string& f : faults) all += "\n  " + f;
    fail(all);
  }

  // Whether I (symmetric) is, or is near enough to be made, a physical inertia: its principal
  // moments non-negative and each at most the sum of the other two. A repair (the moments
  // projected onto that set: negative ones to zero, then the largest brought down and the others
  // up by the same third of the excess, which is the nearest point of the triangle's plane) keeps
  // the principal axes; `note` says what was done, or why not.
  // light: the link's share of the robot's mass when below kLightLinkFraction, else −1.
  static bool physical(Matrix3d& I, const std::string& where, double light, std::string& note) {
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I);
    const Vector3d l = eig.eigenvalues();  // ascending
    const double scale = std::max(l.norm(), 1e-300);
    const double tol = 1e-9 * std::max(1.0, l.cwiseAbs().maxCoeff());
    if (l.minCoeff() >= -tol && l[0] + l[1] >= l[2] - tol) return true;
    Vector3d r = l.cwiseMax(0.0);
    const double excess = r[2] - r[0] - r[1];
    if (excess > 0.0) r += excess / 3.0 * Vector3d(1.0, 1.0, -1.0);
    const double change = (r - l).norm() / scale;
    std::ostringstream s;
    s << where << "principal moments " << l[0] << ", " << l[1] << ", " << l[2];
    if ((change > kInertiaRepairFraction && light < 0.0) || !(r.maxCoeff() > 0.0)) {
      s << (l.minCoeff() < -tol ? " are not positive semi-definite" : " violate the triangle inequality") << ", "
        << 100 * change << " % from the nearest physical inertia (at most " << 100 * kInertiaRepairFraction
        << " % is repaired)";
      note = s.str();
      return false;
    }
    I = eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
    s << " repaired to the nearest physical " << r[0] << ", " << r[1] << ", " << r[2] << " (" << 100 * change
      << " % change";
    if (light >= 0.0) s << "; a light link, " << 100 * light << " % of the robot's mass";
    s << ")";
    note = s.str();
    return true;
  }

  void addCollisions(const urdf::Link& link, int body, const Matrix3d& R_BL, const Vector3d& p_BL) {
    for (const auto& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      Collision col;
      col.link = link.name;
      col.body = body;
      col.R_BG = R_BL * toRotation(c->origin.rotation);
      col.p_BG = p_BL + R_BL * toVector(c->origin.position);
      const urdf::Geometry& g = *c->geometry;
      switch (g.type) {
        case urdf::Geometry::SPHERE:
          col.shape = Collision::Shape::kSphere;
          col.size << static_cast<const urdf::Sphere&>(g).radius, 0.0, 0.0;
          break;
        case urdf::Geometry::BOX: {
          const auto& d = static_cast<const urdf::Box&>(g).dim;
          col.shape = Collision::Shape::kBox;
          col.size << d.x, d.y, d.z;
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(g);
          col.shape = Collision::Shape::kCylinder;
          col.size << cy.radius, cy.length, 0.0;
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(g);
          const std::string path = resolveMeshPath(mesh.filename, source_);
          std::string why = "not found";
          const std::optional<MeshBox> box = path.empty() ? std::nullopt : meshBounds(path, why);
          if (!box) {
            mesh_left_out_ +=
                (mesh_left_out_.empty() ? "" : "; ") + link.name + " (" + mesh.filename + ": " + why + ")";
            ++model_.skipped_mesh_collisions;
            continue;
          }
          // The box in the mesh's frame, the URDF's scale applied; a flat mesh gets a millimetre.
          const Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
          const Vector3d lo = box->lo.cwiseProduct(scale), hi = box->hi.cwiseProduct(scale);
          col.shape = Collision::Shape::kBox;
          col.size = (hi - lo).cwiseAbs().cwiseMax(1e-3);
          col.p_BG += col.R_BG * (0.5 * (lo + hi));
          col.mesh = path;
          if (mesh_links_.find("'" + link.name + "'") == std::string::npos)
            mesh_links_ += (mesh_links_.empty() ? "'" : ", '") + link.name + "'";
          ++meshes_boxed_;
          break;
        }
        default:
          fail("link '" + link.name + "' has a collision shape of unknown type");
      }
      if (!col.size.allFinite() || col.size.minCoeff() < 0.0 || col.size.maxCoeff() <= 0.0) {
        fail("link '" + link.name + "' has a collision shape with invalid size");
      }
      model_.collisions.push_back(col);
    }
  }

  // Depth first, so that every body comes after its parent.
  void visit(const urdf::Link& link, int body, const Matrix3d& R_BL, const Vector3d& p_BL) {
    model_.frames.push_back(Frame{link.name, body, R_BL, p_BL});
    addLinkInertia(link, body, R_BL, p_BL);
    addCollisions(link, body, R_BL, p_BL);
    for (const auto& joint : link.child_joints) {
      const urdf::Pose& X = joint->parent_to_joint_origin_transform;
      const Matrix3d R_BJ = R_BL * toRotation(X.rotation);
      const Vector3d p_BJ = p_BL + R_BL * toVector(X.position);
      const auto child = std::find_if(link.child_links.begin(), link.child_links.end(),
                                      [&](const auto& c) { return c->name == joint->child_link_name; });
      if (child == link.child_links.end()) fail("joint '" + joint->name + "' has no child link");
      switch (joint->type) {
        case urdf::Joint::FIXED:
          visit(**child, body, R_BJ, p_BJ);
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          const int k = static_cast<int>(model_.parent.size());
          addBody((*child)->name, body, joint.get(), R_BJ, p_BJ);
          visit(**child, k, Matrix3d::Identity(), Vector3d::Zero());
          break;
        }
        default:
          fail("joint '" + joint->name + "' is floating, planar or of unknown type; only the root may float");
      }
    }
  }

  // Joint order, mass properties, support sets; then checks that the result is a usable model.
  void finish(const std::vector<std::string>& joint_order) {
    addInertias();
    if (meshes_boxed_ > 0)
      model_.load_report.push_back(std::to_string(meshes_boxed_) +
                                   " mesh collision shapes stand as their bounding boxes, in their own frames (the "
                                   "model and the emulator collide primitives), on " +
                                   mesh_links_);
    if (!mesh_left_out_.empty())
      model_.load_report.push_back(std::to_string(model_.skipped_mesh_collisions) +
                                   " mesh collision shapes left out, unreadable: " + mesh_left_out_);
    const int nb = static_cast<int>(model_.parent.size());
    model_.nj = nb - 1;
    model_.nq = 7 + model_.nj;
    model_.nu = 6 + model_.nj;
    model_.joint_index.assign(nb, -1);

    std::vector<int> order;  // body of each joint, in q order
    if (joint_order.empty()) {
      for (int i = 1; i < nb; ++i) order.push_back(i);
    } else {
      std::map<std::string, int> body_of;
      for (int i = 1; i < nb; ++i) body_of[joint_names_[i]] = i;
      for (const std::string& name : joint_order) {
        const auto it = body_of.find(name);
        if (it == body_of.end()) {
          fail("joint order names '" + name + "', which is not a movable joint of the URDF");
        }
        if (std::find(order.begin(), order.end(), it->second) != order.end()) {
          fail("joint order names '" + name + "' twice");
        }
        order.push_back(it->second);
      }
      if (static_cast<int>(order.size()) != model_.nj) {
        std::string missing;
        for (int i = 1; i < nb; ++i) {
          if (std::find(order.begin(), order.end(), i) == order.end()) {
            missing += (missing.empty() ? "" : ", ") + joint_names_[i];
          }
        }
        fail("joint order leaves out movable joints: " + missing);
      }
    }
    for (int k = 0; k < model_.nj; ++k) {
      model_.joint_index[order[k]] = k;
      model_.joint_names.push_back(joint_names_[order[k]]);
      model_.joint_body.push_back(order[k]);
      model_.limits.push_back(limits_[order[k]]);
    }

    model_.total_mass = 0.0;
    for (int i = 0; i < nb; ++i) {
      const BodyMass& bm = mass_[i];
      Inertia in;
      in.mass = bm.m;
      if (bm.m > 0.0) {
        in.p_BC = bm.h / bm.m;
        const Vector3d& c = in.p_BC;
        in.I_C = bm.I_O - bm.m * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
      }
      model_.inertia.push_back(in);
      model_.total_mass += bm.m;
    }

    model_.support.assign(nb, {});
    for (int i = 1; i < nb; ++i) {
      for (int j = i; j > 0; j = model_.parent[j]) model_.support[i].push_back(j);
    }

    if (!(model_.total_mass > 0.0)) fail("the robot has no mass");
    // A joint whose subtree has no inertia about its axis makes M singular.
    Data data(model_);
    crba(model_, data, model_.neutralConfiguration());
    for (int k = 0; k < model_.nj; ++k) {
      if (!(data.M(6 + k, 6 + k) > 1e-12)) {
        fail("joint '" + model_.joint_names[k] +
             "' moves no mass or inertia about its axis (mass matrix would be singular)");
      }
    }
    if (Eigen::LLT<Eigen::MatrixXd>(data.M).info() != Eigen::Success) {
      fail("mass matrix is not positive definite at the neutral configuration");
    }
  }

 private:
  std::string source_;
  Model& model_;
  struct PendingInertial {
    const urdf::Link* link;
    int body;
    Matrix3d R_BL;
    Vector3d p_BL;
  };
  std::vector<BodyMass> mass_;
  std::vector<PendingInertial> inertials_;  // judged in addInertias
  std::string mesh_links_;                  // links with boxed mesh collisions, quoted, for the report
  std::string mesh_left_out_;               // meshes that could not be read, and why
  int meshes_boxed_ = 0;
  std::vector<std::string> joint_names_;  // per body
  std::vector<JointLimits> limits_;       // per body
};

Model build(const urdf::ModelInterfaceSharedPtr& urdf, const std::string& parse_messages, std::string_view source,
            const std::vector<std::string>& joint_order) {
  if (!urdf) {
    throw InputError(source,
                     "not a valid URDF" + (parse_messages.empty() ? std::string() : " (" + parse_messages + ")"));
  }
  if (!urdf->getRoot()) throw InputError(source, "URDF has no root link");
  Model model;
  model.name = urdf->getName();
  Builder builder(source, model);
  builder.addBody(urdf->getRoot()->name, -1, nullptr, Matrix3d::Identity(), Vector3d::Zero());
  builder.visit(*urdf->getRoot(), 0, Matrix3d::Identity(), Vector3d::Zero());
  builder.finish(joint_order);
  return model;
}

}  // namespace

Model loadUrdfString(const std::string& xml, std::string_view source_name,
                     const std::vector<std::string>& joint_order) {
  const std::vector<std::string> faults = urdfNumberFaults(xml);
  if (!faults.empty()) {
    std::string all = std::to_string(faults.size()) + (faults.size() == 1 ? " bad number" : " bad numbers") + ":";
    for (const std::string& f : faults) all += "\n  " + f;
    throw InputError(source_name, all);
  }
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.messages += e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  return build(urdf, handler.messages, source_name, joint_order);
}

Model loadUrdfFile(const std::string& path, const std::vector<std::string>& joint_order) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadUrdfString(ss.str(), path, joint_order);
}

}  // namespace pronk::model
