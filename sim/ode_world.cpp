#include "sim/ode_world.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>

#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"

namespace pronk::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void toOde(const Matrix3d& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = R(i, j);
    out[4 * i + 3] = 0.0;
  }
}

Matrix3d fromOde(const dReal* R) {
  Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = R[4 * i + j];
  }
  return m;
}

Vector3d vec(const dReal* v) {
  return {v[0], v[1], v[2]};
}

constexpr int kMaxContactsPerPair = 4;
constexpr std::size_t kFeedbackPool = 512;

}  // namespace

struct OdeWorld::Impl {
  const model::Model& model;
  model::Data data;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;          // holds the two below
  dSpaceID robot_space = nullptr;    // the robot's geoms: few, a simple space
  dSpaceID terrain_space = nullptr;  // static terrain: maybe thousands of boxes, hashed
  dJointGroupID contact_group = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<dJointID> joints;  // per body; null for the base
  std::vector<dGeomID> robot_geoms;
  std::vector<int> geom_body;  // per robot geom
  std::vector<int> geom_foot;  // per robot geom: index into feet, or −1
  std::vector<dGeomID> terrain_geoms;
  std::vector<double> terrain_friction;
  std::vector<dJointFeedback> feedback = std::vector<dJointFeedback>(kFeedbackPool);
  std::vector<int> feedback_foot = std::vector<int>(kFeedbackPool);
  std::size_t n_feedback = 0;
  Eigen::VectorXd tau;
  Vector3d force_W = Vector3d::Zero(), torque_W = Vector3d::Zero();
  ContactModel contact;
  double step_dt = 0.0;
  double deepest = 0.0;

  explicit Impl(const model::Model& m) : model(m), data(m), tau(Eigen::VectorXd::Zero(m.nj)) {}

  // Geometry data tags: robot geom k -> k + 1, terrain patch k -> −(k + 1).
  static void* tag(long code) { return reinterpret_cast<void*>(static_cast<std::intptr_t>(code)); }
  static long code(dGeomID g) { return static_cast<long>(reinterpret_cast<std::intptr_t>(dGeomGetData(g))); }

  void collide(dGeomID a, dGeomID b) {
    long ca = code(a), cb = code(b);
    if ((ca > 0) == (cb > 0)) return;  // robot–robot and terrain–terrain pairs never touch here
    if (ca < 0) {
      std::swap(a, b);
      std::swap(ca, cb);
    }
    const int rg = static_cast<int>(ca - 1);
    const int patch = static_cast<int>(-cb - 1);
    dContact c[kMaxContactsPerPair];
    const int n = dCollide(a, b, kMaxContactsPerPair, &c[0].geom, sizeof(dContact));
    const double hk = step_dt * contact.stiffness;
    for (int i = 0; i < n; ++i) {
      c[i].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c[i].surface.mu = terrain_friction[patch];
      c[i].surface.soft_erp = hk / (hk + contact.damping);
      c[i].surface.soft_cfm = 1.0 / (hk + contact.damping);
      deepest = std::max(deepest, static_cast<double>(c[i].geom.depth));
      const dJointID j = dJointCreateContact(world, contact_group, &c[i]);
      dJointAttach(j, bodies[geom_body[rg]], nullptr);
      if (geom_foot[rg] >= 0 && n_feedback < kFeedbackPool) {
        dJointSetFeedback(j, &feedback[n_feedback]);
        feedback_foot[n_feedback++] = geom_foot[rg];
      }
    }
  }

  // The parent space hands over its two sub-spaces (robot, terrain); they are collided against
  // each other, never within themselves, so the legs do not collide with each other.
  static void nearCallback(void* self, dGeomID a, dGeomID b) {
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
      dSpaceCollide2(a, b, self, &Impl::nearCallback);
      return;
    }
    static_cast<Impl*>(self)->collide(a, b);
  }
};

OdeWorld::OdeWorld(const model::Model& model, const WorldConfig& world, const std::vector<int>& foot_collisions)
    : impl_(std::make_unique<Impl>(model)), model_(model), dt_(world.physics_dt), feet_(foot_collisions.size()) {
  static std::once_flag init;
  std::call_once(init, [] { dInitODE2(0); });
  Impl& w = *impl_;
  w.contact = world.contact;
  w.world = dWorldCreate();
  w.space = dSimpleSpaceCreate(nullptr);
  w.robot_space = dSimpleSpaceCreate(w.space);
  w.terrain_space = dHashSpaceCreate(w.space);
  w.contact_group = dJointGroupCreate(0);
  dRandSetSeed(1);
  setGravity(world.gravity);
  // No artificial damping or velocity caps: the physics is what the model says.
  dWorldSetERP(w.world, 0.2);
  dWorldSetCFM(w.world, 1e-10);

  // Bodies at the neutral configuration, where every hinge angle is zero.
  model::forwardKinematics(model, w.data, model.neutralConfiguration());
  for (int i = 0; i < model.nbodies(); ++i) {
    const model::Inertia& in = model.inertia[i];
    dBodyID b = dBodyCreate(w.world);
    dMass m;
    // ODE wants positive mass and inertia on every body; a massless link gets a speck.
    const double mass = std::max(in.mass, 1e-6);
    const Matrix3d I = in.mass > 0 ? in.I_C : Matrix3d::Identity() * 1e-9;
    dMassSetParameters(&m, mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    dBodySetMass(b, &m);
    const Matrix3d& R = w.data.R_WB[i];
    const Vector3d com = w.data.p_WA + w.data.p_AB[i] + R * in.p_BC;
    dBodySetPosition(b, com.x(), com.y(), com.z());
    dMatrix3 Ro;
    toOde(R, Ro);
    dBodySetRotation(b, Ro);
    w.bodies.push_back(b);
  }
  w.joints.assign(model.nbodies(), nullptr);
  for (int i = 1; i < model.nbodies(); ++i) {
    const Vector3d anchor = w.data.p_WA + w.data.p_AB[i];
    const Vector3d axis = w.data.R_WB[i] * model.axis_J[i];
    const model::JointLimits& lim = model.limits[model.joint_index[i]];
    dJointID j;
    if (model.joint_type[i] == model::JointType::kRevolute) {
      j = dJointCreateHinge(w.world, nullptr);
      dJointAttach(j, w.bodies[i], w.bodies[model.parent[i]]);
      dJointSetHingeAnchor(j, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(j, axis.x(), axis.y(), axis.z());
      if (std::isfinite(lim.q_min) && lim.q_min >= -M_PI) dJointSetHingeParam(j, dParamLoStop, lim.q_min);
      if (std::isfinite(lim.q_max) && lim.q_max <= M_PI) dJointSetHingeParam(j, dParamHiStop, lim.q_max);
    } else {
      j = dJointCreateSlider(w.world, nullptr);
      dJointAttach(j, w.bodies[i], w.bodies[model.parent[i]]);
      dJointSetSliderAxis(j, axis.x(), axis.y(), axis.z());
      if (std::isfinite(lim.q_min)) dJointSetSliderParam(j, dParamLoStop, lim.q_min);
      if (std::isfinite(lim.q_max)) dJointSetSliderParam(j, dParamHiStop, lim.q_max);
    }
    w.joints[i] = j;
  }

  // Collision shapes on the bodies, offset from the centre of mass.
  for (std::size_t ci = 0; ci < model.collisions.size(); ++ci) {
    const model::Collision& c = model.collisions[ci];
    dGeomID g = nullptr;
    switch (c.shape) {
      case model::Collision::Shape::kSphere:
        g = dCreateSphere(w.space, c.size.x());
        break;
      case model::Collision::Shape::kBox:
        g = dCreateBox(w.space, c.size.x(), c.size.y(), c.size.z());
        break;
      case model::Collision::Shape::kCylinder:
        g = dCreateCylinder(w.space, c.size.x(), c.size.y());
        break;
    }
    dGeomSetBody(g, w.bodies[c.body]);
    const Vector3d offset = c.p_BG - model.inertia[c.body].p_BC;
    dGeomSetOffsetPosition(g, offset.x(), offset.y(), offset.z());
    dMatrix3 Ro;
    toOde(c.R_BG, Ro);
    dGeomSetOffsetRotation(g, Ro);
    int foot = -1;
    for (std::size_t f = 0; f < foot_collisions.size(); ++f) {
      if (foot_collisions[f] == static_cast<int>(ci)) foot = static_cast<int>(f);
    }
    w.robot_geoms.push_back(g);
    w.geom_body.push_back(c.body);
    w.geom_foot.push_back(foot);
    dGeomSetData(g, Impl::tag(static_cast<long>(w.robot_geoms.size())));
  }
  for (const TerrainPatch& p : world.terrain) {
    dGeomID g;
    if (p.kind == TerrainPatch::Kind::kPlane) {
      g = dCreatePlane(w.terrain_space, -std::sin(p.slope_rad), 0.0, std::cos(p.slope_rad), 0.0);
    } else {
      g = dCreateBox(w.terrain_space, p.size.x(), p.size.y(), p.size.z());
      dGeomSetPosition(g, p.center.x(), p.center.y(), p.center.z());
    }
    w.terrain_geoms.push_back(g);
    w.terrain_friction.push_back(p.friction);
    dGeomSetData(g, Impl::tag(-static_cast<long>(w.terrain_geoms.size())));
  }
}

OdeWorld::~OdeWorld() {
  Impl& w = *impl_;
  dJointGroupDestroy(w.contact_group);
  dSpaceSetCleanup(w.space, 1);
  dSpaceDestroy(w.space);  // destroys the two spaces inside and their geoms
  dWorldDestroy(w.world);  // and the bodies and joints
}

void OdeWorld::setGravity(const Eigen::Vector3d& g) {
  dWorldSetGravity(impl_->world, g.x(), g.y(), g.z());
}

void OdeWorld::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
  Impl& w = *impl_;
  model::forwardKinematics(model_, w.data, q, u);
  for (int i = 0; i < model_.nbodies(); ++i) {
    const Matrix3d& R = w.data.R_WB[i];
    const Vector3d com = w.data.p_WA + w.data.p_AB[i] + R * model_.inertia[i].p_BC;
    const model::Vector6d& V = w.data.V_A[i];
    const Vector3d omega = V.tail<3>();
    const Vector3d v_com = V.head<3>() + omega.cross(com - w.data.p_WA);
    dBodySetPosition(w.bodies[i], com.x(), com.y(), com.z());
    dMatrix3 Ro;
    toOde(R, Ro);
    dBodySetRotation(w.bodies[i], Ro);
    dBodySetLinearVel(w.bodies[i], v_com.x(), v_com.y(), v_com.z());
    dBodySetAngularVel(w.bodies[i], omega.x(), omega.y(), omega.z());
  }
}

void OdeWorld::getState(Eigen::VectorXd& q, Eigen::VectorXd& u) const {
  const Impl& w = *impl_;
  q.resize(model_.nq);
  u.resize(model_.nu);
  const dBodyID base = w.bodies[0];
  const Matrix3d R = fromOde(dBodyGetRotation(base));
  const Vector3d c = R * model_.inertia[0].p_BC;
  const Vector3d omega = vec(dBodyGetAngularVel(base));
  q.head<3>() = vec(dBodyGetPosition(base)) - c;
  q.segment<4>(3) = Eigen::Quaterniond(R).normalized().coeffs();
  u.head<3>() = vec(dBodyGetLinearVel(base)) - omega.cross(c);
  u.segment<3>(3) = R.transpose() * omega;
  for (int i = 1; i < model_.nbodies(); ++i) {
    const int k = model_.joint_index[i];
    if (model_.joint_type[i] == model::JointType::kRevolute) {
      q[7 + k] = dJointGetHingeAngle(w.joints[i]);
      u[6 + k] = dJointGetHingeAngleRate(w.joints[i]);
    } else {
      q[7 + k] = dJointGetSliderPosition(w.joints[i]);
      u[6 + k] = dJointGetSliderPositionRate(w.joints[i]);
    }
  }
}

void OdeWorld::setJointTorques(const Eigen::VectorXd& tau) {
  impl_->tau = tau;
}

void OdeWorld::setBaseWrench(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W) {
  impl_->force_W = force_W;
  impl_->torque_W = torque_W;
}

void OdeWorld::step() {
  step(dt_);
}

void OdeWorld::step(double dt) {
  Impl& w = *impl_;
  const dBodyID base = w.bodies[0];
  const Matrix3d R0 = fromOde(dBodyGetRotation(base));
  const Vector3d c0 = R0 * model_.inertia[0].p_BC;
  const Vector3d v_before = vec(dBodyGetLinearVel(base)) - vec(dBodyGetAngularVel(base)).cross(c0);

  for (int i = 1; i < model_.nbodies(); ++i) {
    const double t = w.tau[model_.joint_index[i]];
    if (model_.joint_type[i] == model::JointType::kRevolute) {
      dJointAddHingeTorque(w.joints[i], t);
    } else {
      dJointAddSliderForce(w.joints[i], t);
    }
  }
  if (!w.force_W.isZero() || !w.torque_W.isZero()) {
    const Vector3d origin = vec(dBodyGetPosition(base)) - c0;
    dBodyAddForceAtPos(base, w.force_W.x(), w.force_W.y(), w.force_W.z(), origin.x(), origin.y(), origin.z());
    dBodyAddTorque(base, w.torque_W.x(), w.torque_W.y(), w.torque_W.z());
  }

  dJointGroupEmpty(w.contact_group);
  w.n_feedback = 0;
  w.deepest = 0.0;
  w.step_dt = dt;
  if (contacts_on_) dSpaceCollide(w.space, &w, &Impl::nearCallback);
  dWorldStep(w.world, dt);

  for (FootContact& f : feet_) f = FootContact{};
  for (std::size_t k = 0; k < w.n_feedback; ++k) {
    FootContact& f = feet_[w.feedback_foot[k]];
    f.in_contact = true;
    f.force_W += vec(w.feedback[k].f1);
  }
  max_penetration_ = w.deepest;
  const Matrix3d R1 = fromOde(dBodyGetRotation(base));
  const Vector3d v_after =
      vec(dBodyGetLinearVel(base)) - vec(dBodyGetAngularVel(base)).cross(R1 * model_.inertia[0].p_BC);
  base_accel_W_ = (v_after - v_before) / dt;
  time_ += dt;
}

double OdeWorld::kineticEnergy() const {
  double T = 0.0;
  for (int i = 0; i < model_.nbodies(); ++i) {
    const dBodyID b = impl_->bodies[i];
    dMass m;
    dBodyGetMass(b, &m);
    const Matrix3d R = fromOde(dBodyGetRotation(b));
    Matrix3d I;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) I(r, c) = m.I[4 * r + c];
    }
    const Vector3d v = vec(dBodyGetLinearVel(b));
    const Vector3d omega = vec(dBodyGetAngularVel(b));
    T += 0.5 * m.mass * v.squaredNorm() + 0.5 * omega.dot(R * I * R.transpose() * omega);
  }
  return T;
}

double OdeWorld::potentialEnergy() const {
  dVector3 g;
  dWorldGetGravity(impl_->world, g);
  double V = 0.0;
  for (const dBodyID b : impl_->bodies) {
    dMass m;
    dBodyGetMass(b, &m);
    V -= m.mass * vec(g).dot(vec(dBodyGetPosition(b)));
  }
  return V;
}

// ODE puts each body's origin at its centre of mass.
void OdeWorld::centreOfMass(Vector3d& p, Vector3d& v) const {
  double mass = 0.0;
  p.setZero();
  v.setZero();
  for (const dBodyID b : impl_->bodies) {
    dMass m;
    dBodyGetMass(b, &m);
    mass += m.mass;
    p += m.mass * vec(dBodyGetPosition(b));
    v += m.mass * vec(dBodyGetLinearVel(b));
  }
  p /= mass;
  v /= mass;
}

}  // namespace pronk::sim
