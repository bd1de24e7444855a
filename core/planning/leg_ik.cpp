#include "core/planning/leg_ik.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <stdexcept>

#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"

namespace pronk::planning {

struct LegIk::Impl {
  const model::Robot& robot;
  model::Data data;
  Eigen::VectorXd q;  // base at the origin, level: world = base frame
  Eigen::MatrixXd J;
  ceres::Solver::Options options;

  explicit Impl(const model::Robot& r) : robot(r), data(r.model), q(r.nominalConfiguration()), J(3, r.model.nu) {
    q.head<3>().setZero();
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 30;
    options.function_tolerance = 1e-14;
    options.gradient_tolerance = 1e-14;
    options.parameter_tolerance = 1e-12;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.num_threads = 1;
  }

  const model::Leg& leg(int i) const {
    if (i < 0 || i >= static_cast<int>(robot.config.legs.size()) || robot.config.legs[i].joints.size() != 3)
      throw std::invalid_argument("LegIk: leg index out of range or not a 3-joint leg");
    return robot.config.legs[i];
  }

  // Foot position for the leg's joints; with J, its 3×3 Jacobian in those joints.
  Eigen::Vector3d foot(const model::Leg& l, const double* ql, double* jac) {
    for (int k = 0; k < 3; ++k) q[7 + l.joints[k]] = ql[k];
    model::forwardKinematics(robot.model, data, q);
    if (jac != nullptr) {
      model::frameTranslationJacobian(robot.model, data, l.foot_frame, J);
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) jac[3 * r + k] = J(r, 6 + l.joints[k]);  // row-major, as Ceres wants
    }
    return data.p_WF[l.foot_frame];
  }
};

namespace {

class FootResidual final : public ceres::SizedCostFunction<3, 3> {
 public:
  FootResidual(LegIk::Impl& ik, const model::Leg& leg, const Eigen::Vector3d& target)
      : ik_(ik), leg_(leg), target_(target) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Vector3d p = ik_.foot(leg_, parameters[0], jacobians != nullptr ? jacobians[0] : nullptr);
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = p - target_;
    return true;
  }

 private:
  LegIk::Impl& ik_;
  const model::Leg& leg_;
  Eigen::Vector3d target_;
};

}  // namespace

LegIk::LegIk(const model::Robot& robot) : impl_(std::make_unique<Impl>(robot)) {}
LegIk::~LegIk() = default;

Eigen::Vector3d LegIk::footPosition(int leg, const Eigen::Vector3d& q_leg) {
  return impl_->foot(impl_->leg(leg), q_leg.data(), nullptr);
}

double LegIk::solve(int leg, const Eigen::Vector3d& p_BF, Eigen::Ref<Eigen::Vector3d> q_leg) {
  const model::Leg& l = impl_->leg(leg);
  if (!p_BF.allFinite()) return std::numeric_limits<double>::infinity();
  double x[3];
  for (int k = 0; k < 3; ++k) {
    const model::JointLimits& lim = impl_->robot.config.joint_limits[l.joints[k]];
    x[k] = std::isfinite(q_leg[k]) ? std::clamp(q_leg[k], lim.q_min, lim.q_max) : 0.5 * (lim.q_min + lim.q_max);
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new FootResidual(*impl_, l, p_BF), nullptr, x);
  for (int k = 0; k < 3; ++k) {
    const model::JointLimits& lim = impl_->robot.config.joint_limits[l.joints[k]];
    problem.SetParameterLowerBound(x, k, lim.q_min);
    problem.SetParameterUpperBound(x, k, lim.q_max);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(impl_->options, &problem, &summary);
  q_leg = Eigen::Map<const Eigen::Vector3d>(x);
  return (footPosition(leg, q_leg) - p_BF).norm();
}

}  // namespace pronk::planning
