// Dynamics of the floating-base model, each checked against a computation that does not share
// its code path: finite differences along the exponential map, energy and power identities,
// closed forms.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/model/algorithms.hpp"
#include "core/model/configuration.hpp"
#include "core/model/urdf_loader.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::model {
namespace {

using test::propertyTestModels;
using test::randomConfiguration;
using test::randomVelocity;

constexpr int kStates = 12;

class Dynamics : public ::testing::TestWithParam<int> {
 protected:
  static const std::vector<test::NamedModel>& models() {
    static const std::vector<test::NamedModel> m = propertyTestModels();
    return m;
  }
  const Model& model() const { return models()[GetParam()].model; }
};

TEST_P(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  Data data(model());
  for (int s = 0; s < kStates; ++s) {
    const Eigen::MatrixXd M = crba(model(), data, randomConfiguration(model(), rng));
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    ASSERT_EQ(llt.info(), Eigen::Success);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
    // Top-left block is the total mass times identity, whatever the state.
    EXPECT_LT((M.topLeftCorner<3, 3>() - model().total_mass * Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

TEST_P(Dynamics, InverseDynamicsEqualsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  std::mt19937 rng(2);
  Data data(model());
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = randomConfiguration(model(), rng);
    const Eigen::VectorXd u = randomVelocity(model(), rng);
    const Eigen::VectorXd u_dot = randomVelocity(model(), rng) * 3.0;
    const Eigen::VectorXd tau = rnea(model(), data, q, u, u_dot);
    computeAll(model(), data, q, u);
    const Eigen::VectorXd expected = data.M * u_dot + data.h;
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()));
    // nonlinearEffects alone agrees with the h of computeAll, and rnea with u̇ = 0 with both.
    EXPECT_LT((nonlinearEffects(model(), data, q, u) - expected + data.M * u_dot).norm(), 1e-9);
  }
}

// uᵀ(Ṁ − 2C)u = 0, with Cu = h − g (the part of h that is not gravity) and Ṁ from central
// differences of M along q(t) = q ⊕ u t.
TEST_P(Dynamics, MassMatrixDerivativeIdentity) {
  std::mt19937 rng(3);
  Data data(model());
  Eigen::VectorXd qp(model().nq), qm(model().nq);
  const double dt = 1e-6;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = randomConfiguration(model(), rng);
    const Eigen::VectorXd u = randomVelocity(model(), rng);
    integrate(model(), q, u, dt, qp);
    integrate(model(), q, u, -dt, qm);
    const Eigen::MatrixXd Mp = crba(model(), data, qp);
    const Eigen::MatrixXd Mm = crba(model(), data, qm);
    const Eigen::MatrixXd M_dot = (Mp - Mm) / (2 * dt);
    computeAll(model(), data, q, u);
    const Eigen::VectorXd Cu = data.h - data.g;
    const double lhs = u.dot(M_dot * u);
    const double rhs = 2.0 * u.dot(Cu);
    EXPECT_NEAR(lhs, rhs, 1e-5 * (1.0 + std::abs(rhs))) << "state " << s;
  }
}

// The gravity term is the gradient of the potential: g = −m J_CoMᵀ g_W, and J_CoM is checked
// against finite differences of the CoM in the kinematics tests.
TEST_P(Dynamics, GravityTermIsGradientOfPotentialEnergy) {
  std::mt19937 rng(4);
  Data data(model());
  for (int s = 0; s < kStates; ++s) {
    crba(model(), data, randomConfiguration(model(), rng));
    const Eigen::VectorXd expected = -model().total_mass * data.J_CoM.transpose() * model().gravity_W;
    EXPECT_LT((data.g - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
  // At zero velocity h is gravity alone.
  const Eigen::VectorXd q = randomConfiguration(model(), rng);
  computeAll(model(), data, q, Eigen::VectorXd::Zero(model().nu));
  EXPECT_LT((data.h - data.g).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_P(Dynamics, KineticEnergyBodyByBodyEqualsHalfUMU) {
  std::mt19937 rng(5);
  Data data(model());
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = randomConfiguration(model(), rng);
    const Eigen::VectorXd u = randomVelocity(model(), rng);
    computeAll(model(), data, q, u);
    EXPECT_NEAR(kineticEnergy(model(), data), 0.5 * u.dot(data.M * u), 1e-9);
  }
}

// A_G u against the momentum summed over bodies, with each body's CoM velocity and angular
// velocity taken from finite differences of its pose: no spatial algebra on this side.
TEST_P(Dynamics, CentroidalMomentumMatchesSumOverBodies) {
  std::mt19937 rng(6);
  const Model& m = model();
  Data data(m), dp(m), dm(m);
  Eigen::VectorXd qp(m.nq), qm(m.nq);
  const double dt = 1e-6;
  for (int s = 0; s < 4; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd u = randomVelocity(m, rng);
    integrate(m, q, u, dt, qp);
    integrate(m, q, u, -dt, qm);
    forwardKinematics(m, dp, qp);
    forwardKinematics(m, dm, qm);
    computeAll(m, data, q, u);
    Eigen::Vector3d P = Eigen::Vector3d::Zero(), L = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.nbodies(); ++i) {
      const Inertia& in = m.inertia[i];
      auto com = [&](const Data& d) { return Eigen::Vector3d(d.p_WA + d.p_AB[i] + d.R_WB[i] * in.p_BC); };
      const Eigen::Vector3d v_c = (com(dp) - com(dm)) / (2 * dt);
      const Eigen::AngleAxisd aa(dp.R_WB[i] * dm.R_WB[i].transpose());
      const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * dt);
      const Eigen::Matrix3d& R = data.R_WB[i];
      P += in.mass * v_c;
      L += R * in.I_C * R.transpose() * w + in.mass * (com(data) - data.p_WCoM).cross(v_c);
    }
    const Vector6d h_G = data.A_G * u;
    EXPECT_LT((h_G.head<3>() - P).norm(), 1e-6 * (1.0 + P.norm()));
    EXPECT_LT((h_G.tail<3>() - L).norm(), 1e-6 * (1.0 + L.norm()));
  }
}

// Torque-free flight without gravity, integrated with u̇ = −M⁻¹h (RK4 over q ⊕ u t): kinetic
// energy, linear momentum and angular momentum about the CoM stay constant. That only holds if
// the Coriolis terms in h are the ones M implies.
TEST_P(Dynamics, TorqueFreeMotionConservesEnergyAndMomentum) {
  Model m = model();
  m.gravity_W.setZero();
  std::mt19937 rng(7);
  Data data(m);
  Eigen::VectorXd q = randomConfiguration(m, rng);
  Eigen::VectorXd u = randomVelocity(m, rng);
  auto accel = [&](const Eigen::VectorXd& qs, const Eigen::VectorXd& us) -> Eigen::VectorXd {
    computeAll(m, data, qs, us);
    return data.M.llt().solve(-data.h);
  };
  auto invariants = [&](const Eigen::VectorXd& qs, const Eigen::VectorXd& us) {
    computeAll(m, data, qs, us);
    Eigen::Matrix<double, 7, 1> r;
    r << 0.5 * us.dot(data.M * us), data.A_G * us;
    return r;
  };
  const Eigen::Matrix<double, 7, 1> start = invariants(q, u);
  const double dt = 2e-4;
  Eigen::VectorXd q2(m.nq), q3(m.nq), q4(m.nq);
  for (int step = 0; step < 2500; ++step) {
    const Eigen::VectorXd a1 = accel(q, u);
    integrate(m, q, u, dt / 2, q2);
    const Eigen::VectorXd u2 = u + dt / 2 * a1;
    const Eigen::VectorXd a2 = accel(q2, u2);
    integrate(m, q, u2, dt / 2, q3);
    const Eigen::VectorXd u3 = u + dt / 2 * a2;
    const Eigen::VectorXd a3 = accel(q3, u3);
    integrate(m, q, u3, dt, q4);
    const Eigen::VectorXd u4 = u + dt * a3;
    const Eigen::VectorXd a4 = accel(q4, u4);
    integrate(m, q, (u + 2 * u2 + 2 * u3 + u4) / 6, dt, q2);
    q = q2;
    u += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
  const Eigen::Matrix<double, 7, 1> end = invariants(q, u);
  EXPECT_NEAR(end[0], start[0], 1e-5 * start[0]) << "kinetic energy";
  EXPECT_LT((end.tail<6>() - start.tail<6>()).norm(), 1e-5 * (1.0 + start.tail<6>().norm())) << "momentum";
  // The motion was not trivial: the joints moved.
  EXPECT_GT(u.tail(m.nj).norm(), 0.1);
}

// The two halves of the loop's pass: placements at the base origin, the base moved to where it
// is, then the rest at u, against one computeAll at the full state. Everything a consumer reads
// must agree: frames, Jacobians, M, h, g, CoM, J_CoM, A_G and the drift.
TEST_P(Dynamics, PlacementsMovedThenCompletedEqualOneFullPass) {
  const Model& m = model();
  std::mt19937 rng(9);
  Data whole(m), halves(m);
  Eigen::MatrixXd J1(6, m.nu), J2(6, m.nu);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd u = randomVelocity(m, rng);
    computeAll(m, whole, q, u);
    Eigen::VectorXd q0 = q;
    q0.head<3>().setZero();
    forwardKinematics(m, halves, q0);
    moveBase(m, halves, q.head<3>());
    computeAllAtPlacements(m, halves, u);
    const double scale = 1.0 + q.head<3>().norm();
    for (std::size_t f = 0; f < m.frames.size(); ++f) {
      const int fi = static_cast<int>(f);
      EXPECT_LT((whole.p_WF[f] - halves.p_WF[f]).norm(), 1e-12 * scale);
      EXPECT_LT((whole.R_WF[f] - halves.R_WF[f]).norm(), 1e-12);
      for (ReferenceFrame rf : {ReferenceFrame::kWorld, ReferenceFrame::kLocal, ReferenceFrame::kLocalWorldAligned}) {
        frameJacobian(m, whole, fi, rf, J1);
        frameJacobian(m, halves, fi, rf, J2);
        EXPECT_LT((J1 - J2).cwiseAbs().maxCoeff(), 1e-10 * scale);
      }
      EXPECT_LT((frameDrift(m, whole, fi) - frameDrift(m, halves, fi)).norm(), 1e-9);
    }
    EXPECT_LT((whole.M - halves.M).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((whole.h - halves.h).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((whole.g - halves.g).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((whole.p_WCoM - halves.p_WCoM).norm(), 1e-12 * scale);
    EXPECT_LT((whole.J_CoM - halves.J_CoM).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((whole.A_G - halves.A_G).cwiseAbs().maxCoeff(), 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, Dynamics, ::testing::Range(0, 4), test::propertyTestModelName);

// A single free rigid body: h is gravity plus Euler's ω × Iω, M is blockdiag(m I, I_B).
TEST(DynamicsClosedForm, FreeRigidBodyFollowsNewtonEuler) {
  const std::string urdf =
      "<robot name=\"brick\"><link name=\"brick\"><inertial><origin xyz=\"0 0 0\"/><mass value=\"2.5\"/>"
      "<inertia ixx=\"0.3\" ixy=\"0.02\" ixz=\"-0.01\" iyy=\"0.5\" iyz=\"0.03\" "
      "izz=\"0.6\"/></inertial></link></robot>";
  const Model model = loadUrdfString(urdf, "brick");
  ASSERT_EQ(model.nu, 6);
  Eigen::Matrix3d I;
  I << 0.3, 0.02, -0.01, 0.02, 0.5, 0.03, -0.01, 0.03, 0.6;
  Data data(model);
  Eigen::VectorXd q(7), u(6);
  q << 1, 2, 3, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).coeffs();
  u << 0.4, -0.3, 0.2, 1.5, -2.0, 0.7;
  computeAll(model, data, q, u);
  const Eigen::Vector3d w = u.tail<3>();
  Eigen::VectorXd h(6);
  h << 0, 0, 2.5 * 9.81, w.cross(I * w);
  EXPECT_LT((data.h - h).norm(), 1e-12);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
  M.topLeftCorner<3, 3>() = 2.5 * Eigen::Matrix3d::Identity();
  M.bottomRightCorner<3, 3>() = I;
  EXPECT_LT((data.M - M).norm(), 1e-12);
}

// A pendulum on a base held by the base's rows: M_jj about a hinge is I_axis + m d².
TEST(DynamicsClosedForm, PendulumInertiaAboutHinge) {
  const std::string urdf =
      "<robot name=\"pendulum\"><link name=\"base\"><inertial><mass value=\"10\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<link name=\"bob\"><inertial><origin xyz=\"0 0 -0.5\"/><mass value=\"2\"/>"
      "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.01\"/></inertial></link>"
      "<joint name=\"hinge\" type=\"continuous\"><parent link=\"base\"/><child link=\"bob\"/>"
      "<origin xyz=\"0.1 0 0\"/><axis xyz=\"0 1 0\"/></joint></robot>";
  const Model model = loadUrdfString(urdf, "pendulum");
  Data data(model);
  Eigen::VectorXd q = model.neutralConfiguration();
  q[7] = 0.3;
  computeAll(model, data, q, Eigen::VectorXd::Zero(model.nu));
  EXPECT_NEAR(data.M(6, 6), 0.02 + 2 * 0.25, 1e-12);
  // Gravity torque about the hinge: m g d sin θ (positive rotation about y swings the bob to −x).
  EXPECT_NEAR(data.g[6], 2 * 9.81 * 0.5 * std::sin(0.3), 1e-12);
}

}  // namespace
}  // namespace pronk::model
