// The control loop's use of the model allocates nothing once Data exists.
#include <gtest/gtest.h>

#include "core/model/algorithms.hpp"
#include "core/model/robot_config.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::model {
namespace {

TEST(ModelNoAllocation, CounterSeesAllocations) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  test::AllocationScope scope;
  Eigen::VectorXd v(100);  // Eigen's heap path
  v.setZero();
  auto* volatile p = new int(3);  // operator new (volatile: the pair may not be elided)
  delete p;
  EXPECT_GE(scope.count(), 2u);
}

TEST(ModelNoAllocation, FullUpdateAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  const Robot robot = loadRobot(test::robotConfigPath("a30"));
  const Model& m = robot.model;
  Data data(m);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  const Eigen::VectorXd u = test::randomVelocity(m, rng);
  const Eigen::VectorXd u_dot = test::randomVelocity(m, rng);
  Eigen::MatrixXd J(6, m.nu), Jt(3, m.nu), Js(12, m.nu);
  Vector6d sink = Vector6d::Zero();
  test::AllocationScope scope;
  for (int k = 0; k < 3; ++k) {
    computeAll(m, data, q, u);
    forwardKinematics(m, data, q);
    moveBase(m, data, u.head<3>());
    computeAllAtPlacements(m, data, u);
    rnea(m, data, q, u, u_dot);
    crba(m, data, q);
    for (std::size_t l = 0; l < robot.config.legs.size(); ++l) {
      const int f = robot.config.legs[l].foot_frame;
      frameJacobian(m, data, f, ReferenceFrame::kLocal, J);
      frameJacobian(m, data, f, ReferenceFrame::kWorld, J);
      frameTranslationJacobian(m, data, f, Js.middleRows(3 * static_cast<int>(l), 3));
      frameTranslationJacobian(m, data, f, Jt);
      sink += frameDrift(m, data, f) + frameVelocity(m, data, f);
    }
    sink[0] += kineticEnergy(m, data);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(sink.allFinite());
}

}  // namespace
}  // namespace pronk::model
