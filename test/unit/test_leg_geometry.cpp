// How legs fold, found from their kinematics: knees back (the a30, the m9) and knees in (the a30
// with its hind knees mirrored, as on ANYmal) alike.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/model/leg_geometry.hpp"
#include "test/support/random_robot.hpp"
#include "test/support/robot_variants.hpp"

namespace pronk::model {
namespace {

struct Named {
  const char* name;
  Robot robot;
};

std::vector<Named> robots() {
  std::vector<Named> out;
  out.push_back({"a30", loadRobot(test::robotConfigPath("a30"))});
  out.push_back({"m9", loadRobot(test::robotConfigPath("m9"))});
  test::A30Variant v;
  v.knees_in = true;
  const std::string path = test::writeA30Variant(v, "knees_in");
  out.push_back({"a30 knees in", loadRobot(path)});
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  return out;
}

TEST(LegGeometry, AFoldedLegBendsTheWayItsStanceDoesWithTheFootUnderTheHip) {
  for (const Named& r : robots()) {
    const Eigen::VectorXd q = foldedJoints(r.robot);
    for (int leg = 0; leg < kLegs; ++leg) {
      SCOPED_TRACE(std::string(r.name) + " " + kRoleLabels[leg]);
      const Leg& l = r.robot.config.legs[leg];
      const int knee = l.joints.back();
      const LegFold fold = legFold(r.robot, leg);
      // Every bundled leg is longest straight, at knee 0.
      EXPECT_NEAR(fold.straight_knee, 0.0, 1e-6);
      const double nominal = r.robot.config.nominal_joints[knee];
      EXPECT_EQ(fold.sign, nominal > 0 ? 1 : -1);
      EXPECT_GT((q[knee] - fold.straight_knee) * fold.sign, 2.5);
      EXPECT_GE(q[knee], r.robot.config.joint_limits[knee].q_min + kFoldMargin - 1e-12);
      EXPECT_LE(q[knee], r.robot.config.joint_limits[knee].q_max - kFoldMargin + 1e-12);
      EXPECT_EQ(q[l.joints[0]], r.robot.config.nominal_joints[l.joints[0]]);
      const Eigen::Vector3d f = footUnderHip(r.robot, leg, q);
      EXPECT_LT(std::abs(f.x()), 1e-9);
      EXPECT_LT(f.z(), -0.05);
    }
  }
}

// A planar two-link leg (thigh l1 from hip to knee, shank l2 from knee to foot, both straight
// down at zero) has its foot under the hip where l1 sin h + l2 sin(h + k) = 0, the foot below
// the hip on the branch h = atan2(−l2 sin k, l1 + l2 cos k).
TEST(LegGeometry, TheA30sFoldIsThePlanarClosedForm) {
  for (const Named& r : robots()) {
    if (std::string(r.name).rfind("a30", 0) != 0) continue;
    const Model& m = r.robot.model;
    const Eigen::VectorXd q = foldedJoints(r.robot);
    for (int leg = 0; leg < kLegs; ++leg) {
      SCOPED_TRACE(std::string(r.name) + " " + kRoleLabels[leg]);
      const Leg& l = r.robot.config.legs[leg];
      const double l1 = -m.p_PJ[m.joint_body[l.joints[2]]].z();
      const double l2 = -m.frames[l.foot_frame].p_BF.z();
      const double k = q[l.joints[2]];
      EXPECT_NEAR(std::abs(k), kMaxFold, 1e-6);
      EXPECT_NEAR(q[l.joints[1]], std::atan2(-l2 * std::sin(k), l1 + l2 * std::cos(k)), 1e-9);
    }
  }
}

}  // namespace
}  // namespace pronk::model
