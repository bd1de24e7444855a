// Support polygons (docs/method.md §2): the convex hull of the stance feet in the ground plane,
// as edges d·p + r ≥ 0 (d the inward unit normal) for the ZMP constraints. Two feet give a line
// and one foot a point: they are inflated to a thin rectangle (default 1 mm wide) and a small
// square (default 1 cm), so every polygon has well-defined edges.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace pronk::planning {

struct PolygonEdge {
  Eigen::Vector2d d;  // inward unit normal
  double r = 0.0;     // d·p + r ≥ 0 inside
};

struct SupportPolygon {
  std::vector<Eigen::Vector2d> vertices;  // counter-clockwise
  std::vector<PolygonEdge> edges;         // edge i from vertex i to vertex i + 1
  bool contains(const Eigen::Vector2d& p, double margin = 0.0) const;
  // Signed distance of p to the boundary: positive inside.
  double margin(const Eigen::Vector2d& p) const;
};

// Empty for no points (flight).
SupportPolygon supportPolygon(std::span<const Eigen::Vector2d> points, double line_width = 0.001,
                              double point_size = 0.01);

}  // namespace pronk::planning
