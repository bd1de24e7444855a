#include "core/planning/support_polygon.hpp"

#include <algorithm>
#include <limits>

namespace pronk::planning {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain; collinear points dropped.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end(), [](const auto& a, const auto& b) { return (a - b).norm() < 1e-9; }), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// A rectangle around segment a–b, `width` across and extended by half of it at both ends.
std::vector<Eigen::Vector2d> thinRectangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width) {
  const Eigen::Vector2d t = (b - a).normalized() * (0.5 * width);
  const Eigen::Vector2d n(-t.y(), t.x());
  return {a - t - n, b + t - n, b + t + n, a - t + n};
}

}  // namespace

bool SupportPolygon::contains(const Eigen::Vector2d& p, double m) const {
  return !edges.empty() && margin(p) >= m;
}

double SupportPolygon::margin(const Eigen::Vector2d& p) const {
  double m = std::numeric_limits<double>::infinity();
  for (const PolygonEdge& e : edges) m = std::min(m, e.d.dot(p) + e.r);
  return edges.empty() ? -std::numeric_limits<double>::infinity() : m;
}

SupportPolygon supportPolygon(std::span<const Eigen::Vector2d> points, double line_width, double point_size) {
  SupportPolygon poly;
  if (points.empty()) return poly;
  std::vector<Eigen::Vector2d> h = hull({points.begin(), points.end()});
  if (h.size() == 1) {
    const Eigen::Vector2d c = h[0], s(0.5 * point_size, 0.5 * point_size);
    h = {c - s, {c.x() + s.x(), c.y() - s.y()}, c + s, {c.x() - s.x(), c.y() + s.y()}};
  } else if (h.size() == 2) {
    h = thinRectangle(h[0], h[1], line_width);
  }
  poly.vertices = h;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& b = h[(i + 1) % h.size()];
    const Eigen::Vector2d t = (b - a).normalized();
    PolygonEdge e;
    e.d = Eigen::Vector2d(-t.y(), t.x());  // left of a counter-clockwise edge: inside
    e.r = -e.d.dot(a);
    poly.edges.push_back(e);
  }
  return poly;
}

}  // namespace pronk::planning
