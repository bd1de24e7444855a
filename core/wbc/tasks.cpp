#include "core/wbc/tasks.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "core/model/algorithms.hpp"
#include "core/wbc/whole_body_controller.hpp"

namespace pronk::wbc {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Two unit tangents completing the terrain normal to a right-handed frame.
void tangents(const Vector3d& n, Vector3d& t1, Vector3d& t2) {
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  t1 = (a - a.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

// The control frame's axes as rows.
Matrix3d controlFrameT(const WbcReference& ref) { return controlFrame(ref.terrain_normal, ref.yaw).transpose(); }

}  // namespace

Matrix3d controlFrame(const Vector3d& n, double yaw) {
  const Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
  // The one direction perpendicular to n in the plane of h and e_z, pointing along h.
  const Vector3d x = (n.z() * h - h.dot(n) * Vector3d::UnitZ()).normalized();
  Matrix3d C;
  C.col(0) = x;
  C.col(1) = n.cross(x);
  C.col(2) = n;
  return C;
}

void EquationsOfMotion::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  rows.A.leftCols(nu) = in.data->M.topRows<6>();
  rows.b = -in.data->h.head<6>();
  for (int f = 0; f < in.feet; ++f) {
    const int s = (*in.stance_index)[f];
    if (s >= 0) rows.A.block(0, nu + 3 * s, 6, 3) = -in.J_foot->block(3 * f, 0, 3, 6).transpose();
  }
}

void StanceFeetStill::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  for (int f = 0; f < in.feet; ++f) {
    const int s = (*in.stance_index)[f];
    if (s < 0) continue;
    rows.A.block(3 * s, 0, 3, nu) = in.J_foot->middleRows(3 * f, 3);
    rows.b.segment<3>(3 * s) = -in.drift_foot->segment<3>(3 * f);
  }
}

void FrictionPyramids::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  const WbcGains& g = *in.gains;
  Vector3d t1, t2;
  const Vector3d& n = in.ref->terrain_normal;
  tangents(n, t1, t2);
  const double weight = in.model->total_mass * in.model->gravity_W.norm();
  for (int f = 0; f < in.feet; ++f) {
    const int s = (*in.stance_index)[f];
    if (s < 0) continue;
    const double mu = g.friction * std::clamp(in.ref->friction_scale[f], 0.0, 1.0);
    const int c = nu + 3 * s, r = 6 * s;
    rows.D.block<1, 3>(r + 0, c) = (t1 - mu * n).transpose();
    rows.D.block<1, 3>(r + 1, c) = -(t1 + mu * n).transpose();
    rows.D.block<1, 3>(r + 2, c) = (t2 - mu * n).transpose();
    rows.D.block<1, 3>(r + 3, c) = -(t2 + mu * n).transpose();
    rows.D.block<1, 3>(r + 4, c) = -n.transpose();
    rows.D.block<1, 3>(r + 5, c) = n.transpose();
    const double load = std::clamp(in.ref->load[f], 0.0, 1.0);
    rows.f[r + 4] = -g.min_normal_force * load;
    rows.f[r + 5] = g.max_normal_force_factor * weight * load;
  }
}

void TorqueLimits::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu, nj = in.model->nj;
  const model::Data& d = *in.data;
  for (int j = 0; j < nj; ++j) {
    auto up = rows.D.row(2 * j);
    up.head(nu) = d.M.row(6 + j);
    for (int f = 0; f < in.feet; ++f) {
      const int s = (*in.stance_index)[f];
      if (s >= 0) up.segment<3>(nu + 3 * s) = -in.J_foot->block(3 * f, 6 + j, 3, 1).transpose();
    }
    rows.D.row(2 * j + 1) = -up;
    rows.f[2 * j] = in.effort[j] - d.h[6 + j];
    rows.f[2 * j + 1] = in.effort[j] + d.h[6 + j];
  }
}

void BaseLinearMotion::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  const WbcReference& ref = *in.ref;
  const WbcGains& g = *in.gains;
  const Matrix3d Ct = controlFrameT(ref);
  const Vector3d p = in.data->p_WF[in.base_frame];
  const Vector3d a = Ct * ref.a_WB + g.base_kd.cwiseProduct(Ct * (ref.v_WB - in.v_base.head<3>())) +
                     g.base_kp.cwiseProduct(Ct * (ref.p_WB - p));
  rows.A.leftCols(nu).noalias() = Ct * in.J_base->topRows<3>();
  rows.b = a - Ct * in.drift_base.head<3>();
}

void CentreOfMassMotion::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  const WbcReference& ref = *in.ref;
  const WbcGains& g = *in.gains;
  const Matrix3d Ct = controlFrameT(ref);
  const Vector3d v_WC = in.data->J_CoM * *in.u;
  const Vector3d a = Ct * ref.a_WC + g.base_kd.cwiseProduct(Ct * (ref.v_WC - v_WC)) +
                     g.base_kp.cwiseProduct(Ct * (ref.p_WC - in.data->p_WCoM));
  for (int f = 0; f < in.feet; ++f) {
    const int s = (*in.stance_index)[f];
    if (s >= 0) rows.A.block<3, 3>(0, nu + 3 * s) = Ct / in.model->total_mass;
  }
  rows.b = a - Ct * in.model->gravity_W;
}

void BaseAngularMotion::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  const WbcReference& ref = *in.ref;
  const WbcGains& g = *in.gains;
  const Matrix3d Ct = controlFrameT(ref);
  const Eigen::AngleAxisd err(ref.q_WB.toRotationMatrix() * in.data->R_WF[in.base_frame].transpose());
  const Vector3d e = err.angle() * err.axis();
  const Vector3d a = Ct * ref.dw_WB + g.orientation_kd.cwiseProduct(Ct * (ref.w_WB - in.v_base.tail<3>())) +
                     g.orientation_kp.cwiseProduct(Ct * e);
  rows.A.leftCols(nu).noalias() = Ct * in.J_base->bottomRows<3>();
  rows.b = a - Ct * in.drift_base.tail<3>();
}

void SwingFeet::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  const WbcReference& ref = *in.ref;
  const WbcGains& g = *in.gains;
  int row = 0;
  for (int f = 0; f < in.feet; ++f) {
    if ((*in.stance_index)[f] >= 0) continue;
    const Vector3d v = in.J_foot->middleRows(3 * f, 3) * *in.u;
    rows.A.block(row, 0, 3, nu) = in.J_foot->middleRows(3 * f, 3);
    rows.b.segment<3>(row) = ref.a_foot[f] + g.swing_kd * (ref.v_foot[f] - v) +
                             g.swing_kp * (ref.p_foot[f] - in.data->p_WF[in.foot_frames[f]]) -
                             in.drift_foot->segment<3>(3 * f);
    row += 3;
  }
}

void LeastForces::fill(const TaskInputs& in, TaskRows rows) const {
  const int nu = in.model->nu;
  rows.A.block(0, nu, 3 * in.stance_feet, 3 * in.stance_feet).setIdentity();
}

LevelShape TaskLevel::shape(int stance_feet, int feet, int nj) const {
  LevelShape s;
  for (const Task* t : tasks) {
    const LevelShape ts = t->shape(stance_feet, feet, nj);
    s.equalities += ts.equalities;
    s.inequalities += ts.inequalities;
  }
  return s;
}

void TaskLevel::fill(const TaskInputs& in, Level& level) const {
  level.A.setZero();
  level.b.setZero();
  level.D.setZero();
  level.f.setZero();
  int eq = 0, ineq = 0;
  for (const Task* t : tasks) {
    const LevelShape s = t->shape(in.stance_feet, in.feet, in.model->nj);
    t->fill(in, TaskRows{level.A.middleRows(eq, s.equalities), level.b.segment(eq, s.equalities),
                         level.D.middleRows(ineq, s.inequalities), level.f.segment(ineq, s.inequalities)});
    eq += s.equalities;
    ineq += s.inequalities;
  }
}

}  // namespace pronk::wbc
