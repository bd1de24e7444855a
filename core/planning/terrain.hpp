// The ground as the planner sees it (no exteroception): a plane fitted through where the feet
// last stood. Footholds land on it (not below the lowest of those feet continued along the base's
// slope), the CoM height is measured from it under the CoM, and the base is tilted to it so that
// front and hind legs keep the same reach on a slope.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/model/robot_config.hpp"

namespace pronk::planning {

// The upward unit normal of ground rising at this gradient (dz/dx, dz/dy).
inline Eigen::Vector3d terrainNormal(const Eigen::Vector2d& gradient) {
  return Eigen::Vector3d(-gradient.x(), -gradient.y(), 1.0).normalized();
}

struct TerrainPlane {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();    // xy the plane is written about, world
  double height = 0.0;                                 // z at centre
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  // dz/dx, dz/dy
  double residual = 0.0;                               // RMS distance of the points from the plane, vertical, m

  double heightAt(const Eigen::Vector2d& xy) const { return height + gradient.dot(xy - centre); }
  Eigen::Vector3d normal() const { return terrainNormal(gradient); }
};

// Points further than this (RMS, m) from the plane fitted through them lie on no one plane (a step).
constexpr double kOnePlaneResidual = 0.015;

// The base's orientation on ground of this gradient at heading yaw: the WBC's control frame
// there (wbc::controlFrame), z along the ground's normal, x in the vertical plane of the heading.
Eigen::Matrix3d baseOnSlope(const Eigen::Vector2d& gradient, double yaw);

// Least-squares plane z = h + g·(xy − c) through the points (c their xy centroid), its slope
// capped at max_slope (rise over run). Points in a line leave the slope across it at zero.
TerrainPlane fitTerrain(const std::array<Eigen::Vector3d, model::kLegs>& points, double max_slope = 0.5);

}  // namespace pronk::planning
