// Kinematics: frame Jacobians in the three reference frames, J̇u, and the CoM Jacobian, each
// against central finite differences of forward kinematics along q ⊕ u t; frame positions of
// the bundled robot against the figures it was built from.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/model/algorithms.hpp"
#include "core/model/configuration.hpp"
#include "core/model/robot_config.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::model {
namespace {

using test::randomConfiguration;
using test::randomVelocity;

constexpr double kDt = 1e-6;

class Kinematics : public ::testing::TestWithParam<int> {
 protected:
  static const std::vector<test::NamedModel>& models() {
    static const std::vector<test::NamedModel> m = test::propertyTestModels();
    return m;
  }
  const Model& model() const { return models()[GetParam()].model; }
};

Eigen::Vector3d rotationRate(const Eigen::Matrix3d& R_plus, const Eigen::Matrix3d& R_minus, bool local) {
  const Eigen::AngleAxisd aa(local ? Eigen::Matrix3d(R_minus.transpose() * R_plus)
                                   : Eigen::Matrix3d(R_plus * R_minus.transpose()));
  return aa.angle() * aa.axis() / (2 * kDt);
}

// Every frame, every reference frame: J u equals the finite-difference velocity.
TEST_P(Kinematics, FrameJacobiansMatchFiniteDifferences) {
  const Model& m = model();
  std::mt19937 rng(10);
  Data data(m), dp(m), dm(m);
  Eigen::VectorXd qp(m.nq), qm(m.nq);
  Eigen::MatrixXd J(6, m.nu), Jt(3, m.nu);
  for (int s = 0; s < 6; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd u = randomVelocity(m, rng);
    integrate(m, q, u, kDt, qp);
    integrate(m, q, u, -kDt, qm);
    forwardKinematics(m, data, q, u);
    forwardKinematics(m, dp, qp);
    forwardKinematics(m, dm, qm);
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      const Eigen::Vector3d v_fd = (dp.p_WF[f] - dm.p_WF[f]) / (2 * kDt);
      const Eigen::Vector3d w_fd = rotationRate(dp.R_WF[f], dm.R_WF[f], false);
      const Eigen::Matrix3d R = data.R_WF[f];
      const double tol = 1e-6 * (1.0 + v_fd.norm() + w_fd.norm());

      frameJacobian(m, data, f, ReferenceFrame::kLocalWorldAligned, J);
      EXPECT_LT(((J * u).head<3>() - v_fd).norm(), tol) << m.frames[f].name;
      EXPECT_LT(((J * u).tail<3>() - w_fd).norm(), tol) << m.frames[f].name;
      EXPECT_LT((frameVelocity(m, data, f) - J * u).norm(), 1e-12);

      frameTranslationJacobian(m, data, f, Jt);
      EXPECT_EQ(Jt, J.topRows<3>());

      frameJacobian(m, data, f, ReferenceFrame::kLocal, J);
      EXPECT_LT(((J * u).head<3>() - R.transpose() * v_fd).norm(), tol);
      EXPECT_LT(((J * u).tail<3>() - rotationRate(dp.R_WF[f], dm.R_WF[f], true)).norm(), tol);

      // World: the velocity of the body-fixed point that is at the world origin now.
      frameJacobian(m, data, f, ReferenceFrame::kWorld, J);
      const Eigen::Vector3d v_origin = v_fd + w_fd.cross(-data.p_WF[f]);
      EXPECT_LT(((J * u).head<3>() - v_origin).norm(), tol * (1.0 + data.p_WF[f].norm()));
      EXPECT_LT(((J * u).tail<3>() - w_fd).norm(), tol);
    }
  }
}

// Column by column as well: a unit velocity in one coordinate moves exactly that column.
TEST_P(Kinematics, JacobianColumnsMatchFiniteDifferences) {
  const Model& m = model();
  std::mt19937 rng(11);
  Data data(m), dp(m), dm(m);
  Eigen::VectorXd qp(m.nq), qm(m.nq);
  Eigen::MatrixXd J(3, m.nu);
  const Eigen::VectorXd q = randomConfiguration(m, rng);
  forwardKinematics(m, data, q);
  const int f = static_cast<int>(m.frames.size()) - 1;
  frameTranslationJacobian(m, data, f, J);
  for (int k = 0; k < m.nu; ++k) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(m.nu, k);
    integrate(m, q, e, kDt, qp);
    integrate(m, q, e, -kDt, qm);
    forwardKinematics(m, dp, qp);
    forwardKinematics(m, dm, qm);
    EXPECT_LT((J.col(k) - (dp.p_WF[f] - dm.p_WF[f]) / (2 * kDt)).norm(), 1e-7) << "column " << k;
  }
}

// One frame's chain alone gives the whole tree's answer: the frame in the base frame, and its
// Jacobian, against the full pass and against finite differences of the chain itself.
TEST_P(Kinematics, FrameChainMatchesTheWholeTree) {
  const Model& m = model();
  std::mt19937 rng(15);
  Data data(m);
  Eigen::MatrixXd J(3, m.nu);
  int checked = 0;
  for (int s = 0; s < 4; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd q_j = q.tail(m.nj);
    forwardKinematics(m, data, q);
    const Eigen::Matrix3d R_WB = data.R_WB[0];
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      if (static_cast<int>(m.support[m.frames[f].body].size()) > FrameChain::kMaxBodies) {
        EXPECT_THROW(frameChain(m, f), std::invalid_argument);
        continue;
      }
      const FrameChain chain = frameChain(m, f);
      const Eigen::Index n = static_cast<Eigen::Index>(chain.bodies.size());
      Eigen::Matrix3Xd Jc(3, n), axes(3, n), Jp(3, n), Jm(3, n);
      const Eigen::Vector3d p_BF = chainFramePosition(m, chain, q_j, Jc, axes);
      EXPECT_LT((p_BF - R_WB.transpose() * (data.p_WF[f] - q.head<3>())).norm(), 1e-12) << m.frames[f].name;
      EXPECT_EQ(chainFramePosition(m, chain, q_j), p_BF);
      frameTranslationJacobian(m, data, f, J);
      for (int c = 0; c < Jc.cols(); ++c) {
        const int k = m.joint_index[chain.bodies[c]];
        EXPECT_LT((Jc.col(c) - R_WB.transpose() * J.col(6 + k)).norm(), 1e-12) << m.frames[f].name;
        Eigen::VectorXd qp = q_j, qm = q_j;
        qp[k] += kDt;
        qm[k] -= kDt;
        const Eigen::Vector3d fd = (chainFramePosition(m, chain, qp) - chainFramePosition(m, chain, qm)) / (2 * kDt);
        EXPECT_LT((Jc.col(c) - fd).norm(), 1e-7) << m.frames[f].name << " joint " << k;
        // The second derivatives a_i × J_j (i ≤ j) against differences of the Jacobian.
        chainFramePosition(m, chain, qp, Jp, axes);
        chainFramePosition(m, chain, qm, Jm, axes);
        chainFramePosition(m, chain, q_j, Jc, axes);
        for (int j = 0; j < n; ++j) {
          if (m.joint_type[chain.bodies[c]] != JointType::kRevolute ||
              m.joint_type[chain.bodies[j]] != JointType::kRevolute)
            continue;
          const Eigen::Vector3d d2 =
              c <= j ? Eigen::Vector3d(axes.col(c).cross(Jc.col(j))) : Eigen::Vector3d(axes.col(j).cross(Jc.col(c)));
          EXPECT_LT((d2 - (Jp.col(j) - Jm.col(j)) / (2 * kDt)).norm(), 1e-6)
              << m.frames[f].name << " " << c << "," << j;
        }
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

// J̇u two ways: the derivative of J(q(t)) u, and the second difference of the position.
TEST_P(Kinematics, DriftMatchesFiniteDifferences) {
  const Model& m = model();
  std::mt19937 rng(12);
  Data data(m), dp(m), dm(m);
  Eigen::VectorXd qp(m.nq), qm(m.nq);
  Eigen::MatrixXd Jp(6, m.nu), Jm(6, m.nu);
  for (int s = 0; s < 6; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd u = randomVelocity(m, rng);
    integrate(m, q, u, kDt, qp);
    integrate(m, q, u, -kDt, qm);
    forwardKinematics(m, data, q, u);
    forwardKinematics(m, dp, qp, u);
    forwardKinematics(m, dm, qm, u);
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      frameJacobian(m, dp, f, ReferenceFrame::kLocalWorldAligned, Jp);
      frameJacobian(m, dm, f, ReferenceFrame::kLocalWorldAligned, Jm);
      const Vector6d fd = (Jp * u - Jm * u) / (2 * kDt);
      const Vector6d drift = frameDrift(m, data, f);
      EXPECT_LT((drift - fd).norm(), 1e-5 * (1.0 + fd.norm())) << m.frames[f].name;
    }
    // Position second difference with a larger step (its error is O(dt²) against roundoff/dt²).
    const double h = 1e-4;
    integrate(m, q, u, h, qp);
    integrate(m, q, u, -h, qm);
    forwardKinematics(m, dp, qp);
    forwardKinematics(m, dm, qm);
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      const Eigen::Vector3d acc = (dp.p_WF[f] - 2 * data.p_WF[f] + dm.p_WF[f]) / (h * h);
      EXPECT_LT((frameDrift(m, data, f).head<3>() - acc).norm(), 1e-4 * (1.0 + acc.norm()));
    }
  }
}

TEST_P(Kinematics, CenterOfMassJacobianMatchesFiniteDifferences) {
  const Model& m = model();
  std::mt19937 rng(13);
  Data data(m);
  Eigen::VectorXd qp(m.nq), qm(m.nq);
  for (int s = 0; s < 8; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd u = randomVelocity(m, rng);
    integrate(m, q, u, kDt, qp);
    integrate(m, q, u, -kDt, qm);
    const Eigen::Vector3d fd = (centerOfMass(m, data, qp) - centerOfMass(m, data, qm)) / (2 * kDt);
    crba(m, data, q);
    EXPECT_LT((data.J_CoM * u - fd).norm(), 1e-6 * (1.0 + fd.norm()));
    EXPECT_LT((data.p_WCoM - centerOfMass(m, data, q)).norm(), 1e-12);
  }
}

TEST_P(Kinematics, IntegrateKeepsUnitQuaternionAndZeroStepIsIdentity) {
  const Model& m = model();
  std::mt19937 rng(14);
  Eigen::VectorXd q = randomConfiguration(m, rng);
  const Eigen::VectorXd q0 = q;
  Eigen::VectorXd next(m.nq);
  integrate(m, q, randomVelocity(m, rng), 0.0, next);
  EXPECT_LT((next - q0).norm(), 1e-15);
  for (int k = 0; k < 1000; ++k) {
    integrate(m, q, randomVelocity(m, rng) * 10.0, 0.01, next);
    q = next;
  }
  EXPECT_TRUE(checkConfiguration(m, q, 1e-12).empty());
}

INSTANTIATE_TEST_SUITE_P(AllModels, Kinematics, ::testing::Range(0, 4), test::propertyTestModelName);

// The a30 at q = 0 is a sum of the offsets in tools/gen-quadruped-urdf: hip (±0.277, ±0.116),
// HAA→HFE (±0.0635, ±0.041, 0), HFE→KFE (0, ±0.109, −0.25), shank 0.30.
TEST(KinematicsClosedForm, BundledRobotFeetAtZeroConfiguration) {
  const Robot robot = loadRobot(test::robotConfigPath("a30"));
  const Model& m = robot.model;
  Data data(m);
  forwardKinematics(m, data, m.neutralConfiguration());
  const struct {
    const char* frame;
    double sx, sy;
  } feet[] = {{"LF_FOOT", 1, 1}, {"RF_FOOT", 1, -1}, {"LH_FOOT", -1, 1}, {"RH_FOOT", -1, -1}};
  for (const auto& foot : feet) {
    const Eigen::Vector3d expected(foot.sx * (0.277 + 0.0635), foot.sy * (0.116 + 0.041 + 0.109), -0.25 - 0.30);
    EXPECT_LT((data.p_WF[m.frameIndex(foot.frame)] - expected).norm(), 1e-12) << foot.frame;
  }
  // Knee bent by θ: the foot swings on a circle of the shank length around the knee.
  Eigen::VectorXd q = m.neutralConfiguration();
  q[7 + m.jointIndex("LF_KFE")] = -0.9;
  forwardKinematics(m, data, q);
  const Eigen::Vector3d knee = data.p_WF[m.frameIndex("LF_SHANK")];
  const Eigen::Vector3d foot = data.p_WF[m.frameIndex("LF_FOOT")];
  EXPECT_NEAR((foot - knee).norm(), 0.30, 1e-12);
  EXPECT_NEAR(foot.x() - knee.x(), 0.30 * std::sin(0.9), 1e-12);
}

// The nominal stance in each config puts the soles on the ground.
TEST(KinematicsClosedForm, NominalStanceFeetTouchTheGround) {
  for (const char* name : {"a30", "m9"}) {
    const Robot robot = loadRobot(test::robotConfigPath(name));
    Data data(robot.model);
    forwardKinematics(robot.model, data, robot.nominalConfiguration());
    for (const Leg& leg : robot.config.legs) {
      EXPECT_NEAR(data.p_WF[leg.foot_frame].z() - robot.config.foot_radius, 0.0, 1e-3) << name << " " << leg.name;
    }
  }
}

}  // namespace
}  // namespace pronk::model
