#include "core/model/algorithms.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cassert>
#include <stdexcept>
#include <string>

namespace pronk::model {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d lin(const Vector6d& m) {
  return m.head<3>();
}
Vector3d ang(const Vector6d& m) {
  return m.tail<3>();
}

Matrix3d skew(const Vector3d& v) {
  Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Motion cross product V ×m W.
Vector6d crossMotion(const Vector6d& V, const Vector6d& W) {
  Vector6d r;
  r.head<3>() = ang(V).cross(lin(W)) + lin(V).cross(ang(W));
  r.tail<3>() = ang(V).cross(ang(W));
  return r;
}

// Force cross product V ×* F.
Vector6d crossForce(const Vector6d& V, const Vector6d& F) {
  Vector6d r;
  r.head<3>() = ang(V).cross(lin(F));
  r.tail<3>() = ang(V).cross(ang(F)) + lin(V).cross(lin(F));
  return r;
}

// Momentum Y V of a spatial inertia (both in A).
Vector6d apply(const SpatialInertia& Y, const Vector6d& V) {
  Vector6d r;
  r.head<3>() = Y.m * lin(V) - Y.h.cross(ang(V));
  r.tail<3>() = Y.I_O * ang(V) + Y.h.cross(lin(V));
  return r;
}

void accumulate(SpatialInertia& into, const SpatialInertia& Y) {
  into.m += Y.m;
  into.h += Y.h;
  into.I_O += Y.I_O;
}

// Rotation about a unit axis (Rodrigues).
Matrix3d axisRotation(const Vector3d& a, double angle) {
  const double s = std::sin(angle);
  const double c = std::cos(angle);
  const Matrix3d K = skew(a);
  return Matrix3d::Identity() + s * K + (1.0 - c) * K * K;
}

Matrix3d baseRotation(const ConstVectorRef& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
}

// Body i in its parent's frame at joint coordinate qi.
void jointPlacement(const Model& model, int i, double qi, Matrix3d& R_PB, Vector3d& p_PB) {
  R_PB = model.R_PJ[i];
  p_PB = model.p_PJ[i];
  if (model.joint_type[i] == JointType::kRevolute) {
    R_PB = R_PB * axisRotation(model.axis_J[i], qi);
  } else {
    p_PB += R_PB * (model.axis_J[i] * qi);
  }
}

int uIndex(const Model& model, int body) {
  return 6 + model.joint_index[body];
}

// Joint column of body i shifted to the point p (A coordinates): [s_v + s_ω × p; s_ω].
Vector6d shifted(const Vector6d& S, const Vector3d& p) {
  Vector6d r;
  r.head<3>() = lin(S) + ang(S).cross(p);
  r.tail<3>() = ang(S);
  return r;
}

// Writes the 6 × nu Jacobian of a point p (A coordinates) on body b: linear rows give the
// velocity of a body-fixed point at p, angular rows the body's angular velocity, world axes.
void pointJacobian(const Model& model, const Data& data, int b, const Vector3d& p, Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.rows() == 6 && J.cols() == model.nu);
  J.setZero();
  const Matrix3d& R0 = data.R_WB[0];
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) = -skew(p) * R0;
  J.block<3, 3>(3, 3) = R0;
  for (int j : model.support[b]) J.col(uIndex(model, j)) = shifted(data.S_A[j], p);
}

void placements(const Model& model, Data& data, const ConstVectorRef& q) {
  assert(q.size() == model.nq);
  data.p_WA = q.head<3>();
  data.R_WB[0] = baseRotation(q);
  data.p_AB[0].setZero();
  for (int i = 1; i < model.nbodies(); ++i) {
    const int p = model.parent[i];
    const Vector3d& a = model.axis_J[i];
    Matrix3d R_PB;
    Vector3d p_PB;
    jointPlacement(model, i, q[7 + model.joint_index[i]], R_PB, p_PB);
    data.R_WB[i] = data.R_WB[p] * R_PB;
    data.p_AB[i] = data.p_AB[p] + data.R_WB[p] * p_PB;
    const Vector3d a_W = data.R_WB[i] * a;
    if (model.joint_type[i] == JointType::kRevolute) {
      data.S_A[i] << data.p_AB[i].cross(a_W), a_W;
    } else {
      data.S_A[i] << a_W, Vector3d::Zero();
    }
  }
  for (std::size_t f = 0; f < model.frames.size(); ++f) {
    const Frame& fr = model.frames[f];
    data.R_WF[f] = data.R_WB[fr.body] * fr.R_BF;
    data.p_WF[f] = data.p_WA + data.p_AB[fr.body] + data.R_WB[fr.body] * fr.p_BF;
  }
  for (int i = 0; i < model.nbodies(); ++i) {
    const Inertia& I = model.inertia[i];
    const Matrix3d& R = data.R_WB[i];
    const Vector3d c = data.p_AB[i] + R * I.p_BC;
    SpatialInertia& Y = data.Y_A[i];
    Y.m = I.mass;
    Y.h = I.mass * c;
    Y.I_O = R * I.I_C * R.transpose() + I.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
  data.has_velocity = false;
}

void velocities(const Model& model, Data& data, const ConstVectorRef& u) {
  assert(u.size() == model.nu);
  const Vector3d v_W = u.head<3>();
  const Vector3d w_W = data.R_WB[0] * u.segment<3>(3);
  data.V_A[0] << v_W, w_W;
  data.a_A[0] << -w_W.cross(v_W), Vector3d::Zero();
  for (int i = 1; i < model.nbodies(); ++i) {
    const int p = model.parent[i];
    const double qd = u[uIndex(model, i)];
    data.V_A[i] = data.V_A[p] + data.S_A[i] * qd;
    data.a_A[i] = data.a_A[p] + crossMotion(data.V_A[i], data.S_A[i]) * qd;
  }
  data.has_velocity = true;
}

// Backward pass of RNEA over the body accelerations in data.a_rnea; writes τ.
void rneaBackward(const Model& model, Data& data, Eigen::VectorXd& tau) {
  for (int i = 0; i < model.nbodies(); ++i) {
    const SpatialInertia& Y = data.Y_A[i];
    data.f_A[i] = apply(Y, data.a_rnea[i]) + crossForce(data.V_A[i], apply(Y, data.V_A[i]));
  }
  for (int i = model.nbodies() - 1; i > 0; --i) {
    tau[uIndex(model, i)] = data.S_A[i].dot(data.f_A[i]);
    data.f_A[model.parent[i]] += data.f_A[i];
  }
  tau.head<3>() = lin(data.f_A[0]);
  tau.segment<3>(3) = data.R_WB[0].transpose() * ang(data.f_A[0]);
}

// Composite inertias, M, g, CoM, J_CoM and A_G from the placement pass.
void compositeInertia(const Model& model, Data& data) {
  const int n = model.nbodies();
  for (int i = 0; i < n; ++i) data.Yc_A[i] = data.Y_A[i];
  for (int i = n - 1; i > 0; --i) accumulate(data.Yc_A[model.parent[i]], data.Yc_A[i]);

  const Matrix3d& R0 = data.R_WB[0];
  Vector6d minus_g;
  minus_g << -model.gravity_W, Vector3d::Zero();
  Eigen::MatrixXd& M = data.M;
  for (int i = 1; i < n; ++i) {
    const int ui = uIndex(model, i);
    const Vector6d F = apply(data.Yc_A[i], data.S_A[i]);
    M(ui, ui) = data.S_A[i].dot(F);
    for (int j = model.parent[i]; j > 0; j = model.parent[j]) {
      const int uj = uIndex(model, j);
      M(uj, ui) = M(ui, uj) = data.S_A[j].dot(F);
    }
    M.block<3, 1>(0, ui) = lin(F);
    M.block<3, 1>(3, ui) = R0.transpose() * ang(F);
    M.block<1, 6>(ui, 0) = M.block<6, 1>(0, ui).transpose();
    data.g[ui] = data.S_A[i].dot(apply(data.Yc_A[i], minus_g));
  }
  const SpatialInertia& Y0 = data.Yc_A[0];
  const Matrix3d Hx = skew(Y0.h);
  M.block<3, 3>(0, 0) = Y0.m * Matrix3d::Identity();
  M.block<3, 3>(0, 3) = -Hx * R0;
  M.block<3, 3>(3, 0) = M.block<3, 3>(0, 3).transpose();
  M.block<3, 3>(3, 3) = R0.transpose() * Y0.I_O * R0;
  const Vector6d g0 = apply(Y0, minus_g);
  data.g.head<3>() = lin(g0);
  data.g.segment<3>(3) = R0.transpose() * ang(g0);

  // The base rows of M are the total momentum: ∂T/∂v_B = P and ∂T/∂ω_WB = R0ᵀ L_A.
  const Vector3d p_AC = Y0.h / Y0.m;
  data.p_WCoM = data.p_WA + p_AC;
  data.J_CoM = M.topRows<3>() / Y0.m;
  const Matrix3d C = skew(p_AC);
  for (int k = 0; k < model.nu; ++k) {
    const Vector3d P_k = M.block<3, 1>(0, k);
    data.A_G.block<3, 1>(0, k) = P_k;
    data.A_G.block<3, 1>(3, k) = R0 * M.block<3, 1>(3, k) - C * P_k;
  }
}

// h = τ at u̇ = 0: the RNEA backward pass over the velocity-product accelerations plus gravity.
void nonlinearEffectsPass(const Model& model, Data& data) {
  Vector6d a_g;
  a_g << -model.gravity_W, Vector3d::Zero();
  for (int i = 0; i < model.nbodies(); ++i) data.a_rnea[i] = data.a_A[i] + a_g;
  rneaBackward(model, data, data.h);
}

}  // namespace

Data::Data(const Model& model)
    : p_WA(Eigen::Vector3d::Zero()),
      R_WB(model.nbodies(), Matrix3d::Identity()),
      p_AB(model.nbodies(), Vector3d::Zero()),
      R_WF(model.frames.size(), Matrix3d::Identity()),
      p_WF(model.frames.size(), Vector3d::Zero()),
      S_A(model.nbodies(), Vector6d::Zero()),
      V_A(model.nbodies(), Vector6d::Zero()),
      a_A(model.nbodies(), Vector6d::Zero()),
      a_rnea(model.nbodies(), Vector6d::Zero()),
      Y_A(model.nbodies()),
      Yc_A(model.nbodies()),
      f_A(model.nbodies(), Vector6d::Zero()),
      M(Eigen::MatrixXd::Zero(model.nu, model.nu)),
      h(Eigen::VectorXd::Zero(model.nu)),
      g(Eigen::VectorXd::Zero(model.nu)),
      tau(Eigen::VectorXd::Zero(model.nu)),
      p_WCoM(Vector3d::Zero()),
      J_CoM(Eigen::MatrixXd::Zero(3, model.nu)),
      A_G(Matrix6Xd::Zero(6, model.nu)) {}

void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q) {
  placements(model, data, q);
}

void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u) {
  placements(model, data, q);
  velocities(model, data, u);
}

const Eigen::MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q) {
  placements(model, data, q);
  compositeInertia(model, data);
  return data.M;
}

const Eigen::VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                            const ConstVectorRef& u_dot) {
  assert(u_dot.size() == model.nu);
  forwardKinematics(model, data, q, u);
  // Base: a = [v̇_B − ω × v_B; R ω̇] plus the fictitious upward acceleration that stands for
  // gravity; joints add S q̈ to the drift that forwardKinematics computed.
  Vector6d a0;
  a0 << u_dot.head<3>() - model.gravity_W, data.R_WB[0] * u_dot.segment<3>(3);
  data.a_rnea[0] = data.a_A[0] + a0;
  for (int i = 1; i < model.nbodies(); ++i) {
    const int p = model.parent[i];
    data.a_rnea[i] = data.a_rnea[p] + (data.a_A[i] - data.a_A[p]) + data.S_A[i] * u_dot[uIndex(model, i)];
  }
  rneaBackward(model, data, data.tau);
  return data.tau;
}

const Eigen::VectorXd& nonlinearEffects(const Model& model, Data& data, const ConstVectorRef& q,
                                        const ConstVectorRef& u) {
  forwardKinematics(model, data, q, u);
  nonlinearEffectsPass(model, data);
  return data.h;
}

void computeAll(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u) {
  placements(model, data, q);
  computeAllAtPlacements(model, data, u);
}

void computeAllAtPlacements(const Model& model, Data& data, const ConstVectorRef& u) {
  velocities(model, data, u);
  nonlinearEffectsPass(model, data);
  compositeInertia(model, data);
}

void moveBase(const Model& model, Data& data, const Eigen::Vector3d& p_WB) {
  const Vector3d shift = p_WB - data.p_WA;
  data.p_WA = p_WB;
  for (std::size_t f = 0; f < model.frames.size(); ++f) data.p_WF[f] += shift;
  data.p_WCoM += shift;
}

void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf, Eigen::Ref<Eigen::MatrixXd> J) {
  const int b = model.frames[frame].body;
  switch (rf) {
    case ReferenceFrame::kWorld:
      // A spatial velocity moved from A's origin to W's origin: the point is −p_WA in A.
      pointJacobian(model, data, b, -data.p_WA, J);
      return;
    case ReferenceFrame::kLocalWorldAligned:
      pointJacobian(model, data, b, data.p_WF[frame] - data.p_WA, J);
      return;
    case ReferenceFrame::kLocal: {
      pointJacobian(model, data, b, data.p_WF[frame] - data.p_WA, J);
      const Matrix3d Rt = data.R_WF[frame].transpose();
      for (int k = 0; k < model.nu; ++k) {
        const Vector6d c = J.col(k);
        J.block<3, 1>(0, k) = Rt * c.head<3>();
        J.block<3, 1>(3, k) = Rt * c.tail<3>();
      }
      return;
    }
  }
}

void frameTranslationJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.rows() == 3 && J.cols() == model.nu);
  const int b = model.frames[frame].body;
  const Vector3d p = data.p_WF[frame] - data.p_WA;
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) = -skew(p) * data.R_WB[0];
  for (int j : model.support[b]) {
    J.col(uIndex(model, j)) = lin(data.S_A[j]) + ang(data.S_A[j]).cross(p);
  }
}

Vector6d frameVelocity(const Model& model, const Data& data, int frame) {
  assert(data.has_velocity);
  const Vector6d& V = data.V_A[model.frames[frame].body];
  return shifted(V, data.p_WF[frame] - data.p_WA);
}

Vector6d frameDrift(const Model& model, const Data& data, int frame) {
  assert(data.has_velocity);
  const int b = model.frames[frame].body;
  const Vector3d p = data.p_WF[frame] - data.p_WA;
  const Vector6d& V = data.V_A[b];
  const Vector6d& a = data.a_A[b];
  const Vector3d v_p = lin(V) + ang(V).cross(p);
  Vector6d r;
  r.head<3>() = lin(a) + ang(a).cross(p) + ang(V).cross(v_p);
  r.tail<3>() = ang(a);
  return r;
}

Eigen::Vector3d centerOfMass(const Model& model, Data& data, const ConstVectorRef& q) {
  placements(model, data, q);
  Vector3d h = Vector3d::Zero();
  double m = 0.0;
  for (int i = 0; i < model.nbodies(); ++i) {
    h += data.Y_A[i].h;
    m += data.Y_A[i].m;
  }
  return data.p_WA + h / m;
}

double kineticEnergy(const Model& model, const Data& data) {
  assert(data.has_velocity);
  double T = 0.0;
  for (int i = 0; i < model.nbodies(); ++i) {
    T += 0.5 * data.V_A[i].dot(apply(data.Y_A[i], data.V_A[i]));
  }
  return T;
}

FrameChain frameChain(const Model& model, int frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
    throw std::invalid_argument("frameChain: no such frame");
  FrameChain chain;
  chain.frame = frame;
  const std::vector<int>& up = model.support[model.frames[frame].body];
  if (static_cast<int>(up.size()) > FrameChain::kMaxBodies)
    throw std::invalid_argument("frameChain: frame '" + model.frames[frame].name + "' is more than " +
                                std::to_string(FrameChain::kMaxBodies) + " joints from the base");
  chain.bodies.assign(up.rbegin(), up.rend());
  return chain;
}

namespace {

Vector3d chainPosition(const Model& model, const FrameChain& chain, const ConstVectorRef& q_j,
                       Eigen::Ref<Eigen::Matrix3Xd>* J, Eigen::Ref<Eigen::Matrix3Xd>* axes) {
  assert(q_j.size() == model.nj);
  const int n = static_cast<int>(chain.bodies.size());
  std::array<Vector3d, FrameChain::kMaxBodies> p_BJ, a_B;  // joint origins and axes in B
  Matrix3d R_BI = Matrix3d::Identity();
  Vector3d p_BI = Vector3d::Zero();
  for (int c = 0; c < n; ++c) {
    const int i = chain.bodies[static_cast<std::size_t>(c)];
    Matrix3d R_PI;
    Vector3d p_PI;
    jointPlacement(model, i, q_j[model.joint_index[i]], R_PI, p_PI);
    p_BI += R_BI * p_PI;
    R_BI = R_BI * R_PI;
    p_BJ[static_cast<std::size_t>(c)] = p_BI;
    a_B[static_cast<std::size_t>(c)] = R_BI * model.axis_J[i];
  }
  const Frame& f = model.frames[static_cast<std::size_t>(chain.frame)];
  const Vector3d p_BF = p_BI + R_BI * f.p_BF;
  if (J != nullptr) {
    assert(J->cols() == n);
    for (int c = 0; c < n; ++c) {
      const std::size_t k = static_cast<std::size_t>(c);
      const int i = chain.bodies[k];
      J->col(c) = model.joint_type[i] == JointType::kRevolute ? Vector3d(a_B[k].cross(p_BF - p_BJ[k])) : a_B[k];
      axes->col(c) = a_B[k];
    }
  }
  return p_BF;
}

}  // namespace

Eigen::Vector3d chainFramePosition(const Model& model, const FrameChain& chain, const ConstVectorRef& q_j) {
  return chainPosition(model, chain, q_j, nullptr, nullptr);
}

Eigen::Vector3d chainFramePosition(const Model& model, const FrameChain& chain, const ConstVectorRef& q_j,
                                   Eigen::Ref<Eigen::Matrix3Xd> J, Eigen::Ref<Eigen::Matrix3Xd> axes) {
  assert(axes.cols() == J.cols());
  return chainPosition(model, chain, q_j, &J, &axes);
}

}  // namespace pronk::model
