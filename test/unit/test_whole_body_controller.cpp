// The whole-body controller: statics in closed form, limits at the solution, priorities, graceful
// degradation, and agreement with a weighted single QP where the tasks do not conflict.
#include <gtest/gtest.h>

#include <eiquadprog/eiquadprog-fast.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <utility>

#include "core/model/algorithms.hpp"
#include "core/model/configuration.hpp"
#include "core/wbc/whole_body_controller.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::wbc {
namespace {

struct Rig {
  model::Robot robot;
  WholeBodyController wbc;
  explicit Rig(const char* name) : robot(model::loadRobot(test::robotConfigPath(name))), wbc(robot, WbcGains{}) {}

  // The reference that holds the present pose still: no error, no motion asked.
  WbcReference holdStill(const Eigen::VectorXd& q) const {
    model::Data d(robot.model);
    model::forwardKinematics(robot.model, d, q);
    WbcReference ref;
    ref.p_WB = q.head<3>();
    ref.q_WB = Eigen::Quaterniond(q[6], q[3], q[4], q[5]);
    for (std::size_t f = 0; f < robot.config.legs.size(); ++f) ref.p_foot[f] = d.p_WF[robot.config.legs[f].foot_frame];
    return ref;
  }
  Eigen::Vector3d com(const Eigen::VectorXd& q) const {
    model::Data d(robot.model);
    return model::centerOfMass(robot.model, d, q);
  }
};

// Σ forces carry the weight and their moment about the CoM vanishes: statics of the whole robot,
// independent of M and h.
void expectStatics(const Rig& s, const Eigen::VectorXd& q, const WbcOutput& out, const WbcReference& ref) {
  const model::Model& m = s.robot.model;
  model::Data d(m);
  model::forwardKinematics(m, d, q);
  const Eigen::Vector3d c = s.com(q);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), T = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < s.robot.config.legs.size(); ++f) {
    if (!ref.stance[f]) {
      EXPECT_EQ(out.force[f].norm(), 0.0);
      continue;
    }
    const Eigen::Vector3d p = d.p_WF[s.robot.config.legs[f].foot_frame];
    F += out.force[f];
    T += (p - c).cross(out.force[f]);
  }
  const double weight = m.total_mass * 9.81;
  EXPECT_LT((F - Eigen::Vector3d(0, 0, weight)).norm(), 1e-6 * weight);
  EXPECT_LT(T.norm(), 1e-6 * weight);
  // Tracking (level 4) runs under the limits' constraints, so through eiquadprog with its
  // 1e-9 regularization: its least-norm bias is of order 1e-5 m/s².
  EXPECT_LT(out.u_dot.norm(), 1e-4);
}

TEST(WholeBodyController, FourLegStanceAtRestCarriesTheWeight) {
  for (const char* name : {"a30", "m9"}) {
    SCOPED_TRACE(name);
    Rig s(name);
    const Eigen::VectorXd q = s.robot.nominalConfiguration();
    const WbcReference ref = s.holdStill(q);
    const WbcOutput& out = s.wbc.update(q, Eigen::VectorXd::Zero(s.robot.model.nu), ref);
    EXPECT_EQ(out.status, QpStatus::kOk);
    expectStatics(s, q, out, ref);
    // Torques are what gravity needs through the legs: τ = g_j − J_jᵀλ (u̇ = 0, u = 0).
    model::Data d(s.robot.model);
    model::computeAll(s.robot.model, d, q, Eigen::VectorXd::Zero(s.robot.model.nu));
    Eigen::VectorXd tau = d.g.tail(12);
    Eigen::MatrixXd J(3, s.robot.model.nu);
    for (std::size_t f = 0; f < 4; ++f) {
      model::frameTranslationJacobian(s.robot.model, d, s.robot.config.legs[f].foot_frame, J);
      tau -= J.rightCols(12).transpose() * out.force[f];
    }
    EXPECT_LT((out.tau - tau).norm(), 1e-6);
    for (int j = 0; j < 12; ++j) EXPECT_DOUBLE_EQ(out.commands[j].tau_ff, out.tau[j]);
  }
}

// Three feet: the hips swung back so the CoM lies inside the triangle of the three that stay.
TEST(WholeBodyController, ThreeLegStanceAtRest) {
  Rig s("a30");
  Eigen::VectorXd q = s.robot.nominalConfiguration();
  for (const model::Leg& leg : s.robot.config.legs) q[7 + leg.joints[1]] += 0.3;  // feet move back: CoM ahead
  model::Data d(s.robot.model);
  model::forwardKinematics(s.robot.model, d, q);
  const Eigen::Vector2d c = s.com(q).head<2>();
  auto foot = [&](int f) { return Eigen::Vector2d(d.p_WF[s.robot.config.legs[f].foot_frame].head<2>()); };
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  int lifted = -1;
  double best = 0.0;
  for (int l = 0; l < 4; ++l) {  // the triangle that holds the CoM with the widest margin
    std::vector<Eigen::Vector2d> t;
    for (int f = 0; f < 4; ++f) {
      if (f != l) t.push_back(foot(f));
    }
    double margin = 1e9;
    const double orient = cross(t[1] - t[0], t[2] - t[0]) > 0 ? 1.0 : -1.0;
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector2d a = t[e], b = t[(e + 1) % 3];
      margin = std::min(margin, orient * cross(b - a, c - a) / (b - a).norm());
    }
    if (margin > best) {
      best = margin;
      lifted = l;
    }
  }
  ASSERT_GE(lifted, 0);
  ASSERT_GT(best, 0.01) << "no support triangle holds the CoM";
  WbcReference ref = s.holdStill(q);
  ref.stance[lifted] = false;
  const WbcOutput& out = s.wbc.update(q, Eigen::VectorXd::Zero(s.robot.model.nu), ref);
  EXPECT_EQ(out.status, QpStatus::kOk);
  expectStatics(s, q, out, ref);
}

// A hard shove asked of the base: the limits hold, the equations of motion and the contacts hold
// exactly, the tracking gives way.
TEST(WholeBodyController, LimitsHoldAndInfeasibleTrackingDegradesGracefully) {
  for (const char* name : {"a30", "m9"}) {
    SCOPED_TRACE(name);
    Rig s(name);
    std::mt19937 rng(4);
    std::normal_distribution<double> nd(0.0, 1.0);
    const double mu = WbcGains{}.friction;
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = s.robot.nominalConfiguration();
      Eigen::VectorXd u = Eigen::VectorXd::Zero(s.robot.model.nu);
      for (int i = 0; i < 6; ++i) u[i] = 0.3 * nd(rng);
      WbcReference ref = s.holdStill(q);
      ref.a_WB = Eigen::Vector3d(nd(rng), nd(rng), nd(rng)) * 30.0;  // far beyond what friction allows
      ref.dw_WB = Eigen::Vector3d(nd(rng), nd(rng), nd(rng)) * 50.0;
      if (trial % 2) ref.stance[trial % 4] = false;
      const WbcOutput& out = s.wbc.update(q, u, ref);
      ASSERT_NE(out.status, QpStatus::kFailed);
      const HierarchicalQp& qp = s.wbc.solver();
      const Eigen::VectorXd& x = qp.x();
      EXPECT_LT((qp.levels()[0].A * x - qp.levels()[0].b).norm(), 1e-8) << "equations of motion";
      EXPECT_LT((qp.levels()[1].A * x - qp.levels()[1].b).norm(), 1e-8) << "stance feet move";
      EXPECT_EQ(qp.levelStatus(2), QpStatus::kOk) << "limits themselves are feasible";
      for (int f = 0; f < 4; ++f) {
        const Eigen::Vector3d& F = out.force[f];
        if (!ref.stance[f]) continue;
        EXPECT_GE(F.z(), WbcGains{}.min_normal_force - 1e-6);
        EXPECT_LE(std::abs(F.x()), mu * F.z() + 1e-6);
        EXPECT_LE(std::abs(F.y()), mu * F.z() + 1e-6);
      }
      for (int j = 0; j < 12; ++j) {
        EXPECT_LE(std::abs(out.tau[j]), s.robot.config.joint_limits[j].effort + 1e-6);
      }
      EXPECT_GT((qp.levels()[3].A * x - qp.levels()[3].b).norm(), 1.0) << "the shove cannot be followed";
    }
  }
}

// Where no task conflicts, one weighted QP (equations of motion and contacts as constraints,
// tracking weighted far above force minimization) finds the same accelerations.
TEST(WholeBodyController, AgreesWithAWeightedSingleQpWhereTasksAreCompatible) {
  Rig s("m9");
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(s.robot.model.nu);
  u[0] = 0.1;
  u[5] = 0.2;
  WbcReference ref = s.holdStill(q);
  ref.a_WB = {0.5, -0.3, 0.2};
  ref.dw_WB = {0.0, 0.5, 0.3};
  const WbcOutput& out = s.wbc.update(q, u, ref);
  ASSERT_EQ(out.status, QpStatus::kOk);
  const auto& L = s.wbc.solver().levels();
  const int n = static_cast<int>(L[0].A.cols());
  const double w_track = 1e6, w_force = 1.0;
  Eigen::MatrixXd H = w_track * L[3].A.transpose() * L[3].A + w_force * L[4].A.transpose() * L[4].A;
  H.diagonal().array() += 1e-9;
  Eigen::VectorXd g = -w_track * L[3].A.transpose() * L[3].b - w_force * L[4].A.transpose() * L[4].b;
  Eigen::MatrixXd CE(L[0].A.rows() + L[1].A.rows(), n);
  CE << L[0].A, L[1].A;
  Eigen::VectorXd ce0(CE.rows());
  ce0 << -L[0].b, -L[1].b;
  const Eigen::MatrixXd CI = -L[2].D;
  const Eigen::VectorXd ci0 = L[2].f;
  eiquadprog::solvers::EiquadprogFast solver;
  solver.reset(static_cast<std::size_t>(n), static_cast<std::size_t>(CE.rows()), static_cast<std::size_t>(CI.rows()));
  Eigen::VectorXd x(n);
  ASSERT_EQ(solver.solve_quadprog(H, g, CE, ce0, CI, ci0, x), eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL);
  EXPECT_LT((x.head(s.robot.model.nu) - out.u_dot).norm(), 1e-3 * (1.0 + out.u_dot.norm()));
  // And no level of the hierarchy does worse than the weighted QP at its own task.
  for (int k : {0, 1, 3}) {
    EXPECT_LE((L[k].A * s.wbc.solver().x() - L[k].b).norm(), (L[k].A * x - L[k].b).norm() + 1e-6) << "level " << k;
  }
}

TEST(WholeBodyController, LoadRampBoundsTheNormalForce) {
  Rig s("a30");
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  WbcReference ref = s.holdStill(q);
  ref.load[0] = 0.05;  // LF just touched down, or about to lift off
  const WbcOutput& out = s.wbc.update(q, Eigen::VectorXd::Zero(s.robot.model.nu), ref);
  EXPECT_NE(out.status, QpStatus::kFailed);
  const double weight = s.robot.model.total_mass * 9.81;
  EXPECT_LE(out.force[0].z(), 0.05 * WbcGains{}.max_normal_force_factor * weight + 1e-6);
  EXPECT_GE(out.force[0].z(), 0.05 * WbcGains{}.min_normal_force - 1e-6);
}

// The control frame: the terrain normal as z, x in the vertical plane of the heading, pointing
// along it; on level ground the heading frame.
TEST(WholeBodyController, TheControlFrameIsTheHeadingOnTheTerrain) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.5 * u(rng), 0.5 * u(rng), 1.0).normalized();
    const double yaw = 3.0 * u(rng);
    const Eigen::Matrix3d C = controlFrame(n, yaw);
    EXPECT_LT((C.transpose() * C - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(C.determinant(), 1.0, 1e-12);
    EXPECT_LT((C.col(2) - n).norm(), 1e-12);
    EXPECT_NEAR(C.col(0).dot(Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0)), 0.0, 1e-12);
    EXPECT_GT(C.col(0).dot(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0)), 0.0);
  }
  EXPECT_LT((controlFrame(Eigen::Vector3d::UnitZ(), 0.7) - Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix())
                .norm(),
            1e-12);
}

// The friction pyramids stand on the terrain normal: on ground tilted 45° no vertical force is
// inside them (tan 45° = 1 > μ√2, the pyramid's widest), so the feet push along the ground's
// rise and the base accelerates down the slope instead of holding still on forces that would slip.
TEST(WholeBodyController, TheFrictionPyramidsAreAboutTheTerrainNormal) {
  Rig s("a30");
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  WbcReference ref = s.holdStill(q);
  const double tilt = M_PI / 4;
  ref.terrain_normal = Eigen::Vector3d(-std::sin(tilt), 0.0, std::cos(tilt));  // rising towards +x
  const WbcOutput& out = s.wbc.update(q, Eigen::VectorXd::Zero(s.robot.model.nu), ref);
  ASSERT_NE(out.status, QpStatus::kFailed);
  const double mu = WbcGains{}.friction, cone = std::atan(mu * std::sqrt(2.0));
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (int f = 0; f < 4; ++f) {
    const double fn = out.force[f].dot(ref.terrain_normal);
    ASSERT_GT(fn, 0.0) << f;
    const double angle = std::acos(std::min(1.0, fn / out.force[f].norm()));
    EXPECT_LE(angle, cone + 1e-6) << "foot " << f << " outside the cone about the normal";
    F += out.force[f];
  }
  // Their sum leans uphill at least by the part of the tilt the pyramids do not cover.
  EXPECT_GT(-F.x() / F.z(), 0.99 * std::tan(tilt - cone));
  EXPECT_LT(out.u_dot[0], -0.5) << "the base gives way down the slope";
}

// A foot's friction_scale narrows its pyramid alone: asked for a shove, every stance foot's
// tangential force stays within μ·scale of its normal force, and the scaled foot's goes to its
// narrower edge while the others keep theirs.
TEST(WholeBodyController, AFootsFrictionScaleNarrowsItsPyramid) {
  Rig s("a30");
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  WbcReference ref = s.holdStill(q);
  ref.a_WB = Eigen::Vector3d(20.0, 0.0, 0.0);  // far beyond what friction allows
  const double mu = WbcGains{}.friction;
  ref.friction_scale = {0.3, 1.0, 1.0, 1.0};
  const WbcOutput& out = s.wbc.update(q, Eigen::VectorXd::Zero(s.robot.model.nu), ref);
  ASSERT_NE(out.status, QpStatus::kFailed);
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d& F = out.force[f];
    const double m = mu * ref.friction_scale[f];
    EXPECT_LE(std::abs(F.x()), m * F.z() + 1e-6) << f;
    EXPECT_LE(std::abs(F.y()), m * F.z() + 1e-6) << f;
    // The shove takes every foot to its pyramid's forward edge.
    EXPECT_NEAR(F.x(), m * F.z(), 1e-3 * F.z()) << f;
  }
}

// Tracking the CoM: the WBC asks its acceleration of the contact forces (Newton's law, Σλ/m + g);
// checked against the CoM's acceleration the solution's u̇ gives, by central differences of the
// model's CoM velocity J_CoM(q) u along (u, u̇), with the base and the legs moving.
TEST(WholeBodyController, TheCentreOfMassMotionIsWhatTheModelsCoMDoes) {
  for (const char* name : {"a30", "m9"}) {
    SCOPED_TRACE(name);
    Rig s(name);
    const model::Model& m = s.robot.model;
    const Eigen::VectorXd q = s.robot.nominalConfiguration();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu);
    u.head<6>() << 0.3, -0.1, 0.05, 0.1, -0.2, 0.3;
    model::Data d(m);
    model::computeAll(m, d, q, u);
    WbcReference ref = s.holdStill(q);  // four feet down: the CoM and the base's turn are both reachable
    ref.track_com = true;
    ref.p_WC = d.p_WCoM + Eigen::Vector3d(0.004, -0.003, 0.002);
    ref.v_WC = d.J_CoM * u + Eigen::Vector3d(0.02, 0.01, -0.01);
    ref.a_WC = Eigen::Vector3d(0.5, -0.3, 0.8);
    const WbcGains g;
    const Eigen::Vector3d a_asked = ref.a_WC + g.base_kd.cwiseProduct(ref.v_WC - d.J_CoM * u) +
                                    g.base_kp.cwiseProduct(ref.p_WC - d.p_WCoM);  // the control frame is W here
    const WbcOutput& out = s.wbc.update(q, u, ref);
    ASSERT_EQ(out.status, QpStatus::kOk);
    // The CoM's and the base origin's velocities (world) a time h along (u, u̇).
    const auto velocities = [&](double h) {
      Eigen::VectorXd q_h(m.nq);
      model::integrate(m, q, u, h, q_h);
      model::Data dh(m);
      const Eigen::VectorXd u_h = u + h * out.u_dot;
      model::computeAll(m, dh, q_h, u_h);
      return std::pair<Eigen::Vector3d, Eigen::Vector3d>(dh.J_CoM * u_h, u_h.head<3>());  // v_B: world axes
    };
    const double h = 1e-6;
    const auto [vC_plus, vB_plus] = velocities(h);
    const auto [vC_minus, vB_minus] = velocities(-h);
    const Eigen::Vector3d a_C = (vC_plus - vC_minus) / (2 * h), a_B = (vB_plus - vB_minus) / (2 * h);
    EXPECT_LT((a_C - a_asked).norm(), 1e-4 * (1.0 + a_asked.norm()));
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& f : out.force) F += f;
    EXPECT_LT((F / m.total_mass + m.gravity_W - a_C).norm(), 1e-4 * (1.0 + a_C.norm()));
    // Not the base's acceleration (the base turns about the CoM): tracking the base would fail.
    EXPECT_GT((a_B - a_C).norm(), 0.01);
  }
}

TEST(WholeBodyController, UpdateAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  Rig s("a30");
  const Eigen::VectorXd q = s.robot.nominalConfiguration();
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(s.robot.model.nu);
  WbcReference four = s.holdStill(q), two = four;
  two.stance[1] = two.stance[2] = false;
  two.track_com = true;  // and the CoM's task in place of the base's
  s.wbc.update(q, u, four);
  s.wbc.update(q, u, two);
  test::AllocationScope scope;
  for (int k = 0; k < 5; ++k) {
    s.wbc.update(q, u, four);
    s.wbc.update(q, u, two);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace pronk::wbc
