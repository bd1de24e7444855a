// The terrain plane through the feet, and the base orientation on it, against planes and
// normals computed directly.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/planning/terrain.hpp"

namespace pronk::planning {
namespace {

TEST(Terrain, FitRecoversThePlaneUnderFourFeetAndTheBaseStandsNormalToIt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d g(0.3 * u(rng), 0.3 * u(rng));
    const double h = u(rng);
    auto z = [&](const Eigen::Vector2d& xy) { return h + g.dot(xy); };
    std::array<Eigen::Vector3d, 4> feet;
    // A stance: the corners of a 0.7 × 0.5 m rectangle, each foot up to 10 cm off.
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d xy(2.0 + (i < 2 ? 0.35 : -0.35) + 0.1 * u(rng),
                               -1.0 + (i % 2 ? -0.25 : 0.25) + 0.1 * u(rng));
      feet[i] << xy, z(xy);
    }
    const TerrainPlane p = fitTerrain(feet);
    EXPECT_LT((p.gradient - g).norm(), 1e-4);
    EXPECT_LT(p.residual, 1e-4);
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector2d xy(2.0 + u(rng), -1.0 + u(rng));
      EXPECT_NEAR(p.heightAt(xy), z(xy), 1e-4);
    }
    const double yaw = 3.0 * u(rng);
    const Eigen::Matrix3d R = baseOnSlope(g, yaw);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d normal = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
    EXPECT_LT((R.col(2) - normal).norm(), 1e-12) << "the base's z is the ground's normal";
    // Its x axis lies in the vertical plane of the heading, and in the ground.
    const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0), fwd(std::cos(yaw), std::sin(yaw), 0.0);
    EXPECT_NEAR(R.col(0).dot(left), 0.0, 1e-12);
    EXPECT_GT(R.col(0).dot(fwd), 0.0);
    EXPECT_NEAR(R.col(0).dot(normal), 0.0, 1e-12);
  }
}

TEST(Terrain, LevelGroundGivesALevelBaseAtTheHeading) {
  std::array<Eigen::Vector3d, 4> feet{Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Vector3d(0.3, -0.2, 0.1),
                                      Eigen::Vector3d(-0.3, 0.2, 0.1), Eigen::Vector3d(-0.3, -0.2, 0.1)};
  const TerrainPlane p = fitTerrain(feet);
  EXPECT_LT(p.gradient.norm(), 1e-12);
  EXPECT_NEAR(p.heightAt(Eigen::Vector2d(5, 5)), 0.1, 1e-12);
  const Eigen::Matrix3d R = baseOnSlope(p.gradient, 0.7);
  EXPECT_LT((R - Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-12);
}

TEST(Terrain, OneFootDownAStepIsNoPlane) {
  // Three feet on the platform, one 10 cm below it: no plane holds all four; the best one misses
  // each by 2.5 cm (the residuals of a rectangle's corners are ± a quarter of the offset).
  std::array<Eigen::Vector3d, 4> feet{Eigen::Vector3d(0.3, 0.2, -0.1), Eigen::Vector3d(0.3, -0.2, 0.0),
                                      Eigen::Vector3d(-0.3, 0.2, 0.0), Eigen::Vector3d(-0.3, -0.2, 0.0)};
  EXPECT_NEAR(fitTerrain(feet).residual, 0.025, 1e-4);
}

TEST(Terrain, FeetInALineLeaveTheSlopeAcrossItLevel) {
  // A pronk lands all feet at once, a pace stands on one side: the points can be collinear.
  std::array<Eigen::Vector3d, 4> feet;
  for (int i = 0; i < 4; ++i) feet[i] = Eigen::Vector3d(0.2 * i, 0.0, 0.1 * 0.2 * i);
  const TerrainPlane p = fitTerrain(feet);
  EXPECT_NEAR(p.gradient.x(), 0.1, 1e-3);
  EXPECT_NEAR(p.gradient.y(), 0.0, 1e-12);
}

TEST(Terrain, ASteeperFitIsCappedAtTheMaximumSlope) {
  std::array<Eigen::Vector3d, 4> feet{Eigen::Vector3d(0.3, 0.2, 0.6), Eigen::Vector3d(0.3, -0.2, 0.6),
                                      Eigen::Vector3d(-0.3, 0.2, 0.0), Eigen::Vector3d(-0.3, -0.2, 0.0)};
  const TerrainPlane p = fitTerrain(feet, 0.5);
  EXPECT_NEAR(p.gradient.norm(), 0.5, 1e-12);
  EXPECT_GT(p.gradient.x(), 0.0);
  // A NaN foot gives no plane but a level one, never a NaN orientation.
  feet[0].z() = std::nan("");
  EXPECT_TRUE(fitTerrain(feet).gradient.allFinite());
}

}  // namespace
}  // namespace pronk::planning
