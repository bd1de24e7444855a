#include "core/planning/terrain.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "core/wbc/tasks.hpp"

namespace pronk::planning {

Eigen::Matrix3d baseOnSlope(const Eigen::Vector2d& gradient, double yaw) {
  return wbc::controlFrame(terrainNormal(gradient), yaw);
}

TerrainPlane fitTerrain(const std::array<Eigen::Vector3d, model::kLegs>& points, double max_slope) {
  TerrainPlane p;
  for (const Eigen::Vector3d& q : points) {
    p.centre += q.head<2>() / static_cast<double>(model::kLegs);
    p.height += q.z() / model::kLegs;
  }
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& q : points) {
    const Eigen::Vector2d d = q.head<2>() - p.centre;
    A += d * d.transpose();
    b += d * (q.z() - p.height);
  }
  // Along a direction with no spread of the points (all in a line) the slope is unknown: a small
  // ridge (1 mm² of spread) leaves it at zero there and changes nothing where the feet are apart.
  A += 1e-6 * Eigen::Matrix2d::Identity();
  p.gradient = A.ldlt().solve(b);
  if (!p.gradient.allFinite()) p.gradient.setZero();
  const double s = p.gradient.norm();
  if (s > max_slope) p.gradient *= max_slope / s;
  for (const Eigen::Vector3d& q : points) p.residual += std::pow(q.z() - p.heightAt(q.head<2>()), 2) / model::kLegs;
  p.residual = std::sqrt(p.residual);
  return p;
}

}  // namespace pronk::planning
