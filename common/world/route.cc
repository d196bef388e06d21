#include "common/world/route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace dnmpc {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRoundingCorners = 16;  // per full turn, for discs and rounded corners

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain: the convex hull, CCW, without collinear points.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const Eigen::Vector2d& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The points of a polygon with kRoundingCorners corners circumscribing the circle (c, r).
void addCircumscribed(const Eigen::Vector2d& c, double r, std::vector<Eigen::Vector2d>* points) {
  const double outer = r / std::cos(kPi / kRoundingCorners);
  for (int i = 0; i < kRoundingCorners; ++i) {
    const double a = 2.0 * kPi * i / kRoundingCorners;
    points->push_back(c + outer * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
}

bool strictlyInside(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (cross(polygon[i], polygon[(i + 1) % polygon.size()], p) <= 1e-12) return false;
  }
  return true;
}

// Where the ray from p along `direction` leaves the convex polygon it starts in.
Eigen::Vector2d exitPoint(const Eigen::Vector2d& p, const Eigen::Vector2d& direction,
                          const std::vector<Eigen::Vector2d>& polygon) {
  double t_exit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon[i];
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - a;
    const Eigen::Vector2d outward(edge.y(), -edge.x());
    const double rate = outward.dot(direction);
    if (rate > 1e-12) t_exit = std::min(t_exit, outward.dot(a - p) / rate);
  }
  return p + (t_exit * 1.001 + 1e-6) * direction;
}

}  // namespace

std::vector<Eigen::Vector2d> inflatedFootprint(const Obstacle& obstacle, double clearance_m) {
  std::vector<Eigen::Vector2d> points;
  if (obstacle.shape == Obstacle::Shape::kDisc) {
    addCircumscribed(obstacle.centre_m, obstacle.radius_m + clearance_m, &points);
  } else if (clearance_m > 0.0) {
    for (const Eigen::Vector2d& c : obstacle.corners_m) addCircumscribed(c, clearance_m, &points);
  } else {
    points = obstacle.corners_m;
  }
  return convexHull(points);
}

bool segmentEntersPolygon(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                          const std::vector<Eigen::Vector2d>& polygon) {
  // Cyrus-Beck: the part of a + t (b - a), t in [0, 1], inside every edge's half-plane.
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  const double scale = 1e-9 * (1.0 + d.norm());
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d p = polygon[i];
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - p;
    const Eigen::Vector2d inward(-edge.y(), edge.x());  // CCW: the interior is on the left
    const double unit = inward.norm();
    const double start = inward.dot(a - p) / unit;  // signed distance inside at t = 0
    const double rate = inward.dot(d) / unit;
    if (std::abs(rate) < 1e-15) {
      if (start <= scale) return false;  // parallel, on or outside this edge
      continue;
    }
    const double t = -start / rate;
    if (rate > 0.0) t0 = std::max(t0, t); else t1 = std::min(t1, t);
    if (t1 - t0 <= 1e-9) return false;
  }
  // Inside for a stretch: deeper than the tolerance at its midpoint?
  const Eigen::Vector2d mid = a + 0.5 * (t0 + t1) * d;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d p = polygon[i];
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - p;
    if (Eigen::Vector2d(-edge.y(), edge.x()).normalized().dot(mid - p) <= scale) return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> routeAround(const std::vector<Obstacle>& obstacles,
                                         const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                         double clearance_m) {
  if (!from.allFinite() || !to.allFinite() || !(clearance_m >= 0.0)) {
    throw std::invalid_argument("routeAround: finite points and a clearance >= 0");
  }
  std::vector<std::vector<Eigen::Vector2d>> polygons;
  for (const Obstacle& o : obstacles) polygons.push_back(inflatedFootprint(o, clearance_m));
  // Endpoints inside a grown footprint leave it along the straight line first.
  Eigen::Vector2d start = from, end = to;
  std::vector<Eigen::Vector2d> head{from}, tail{to};
  const auto outwards = [](const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& c : polygon) centre += c;
    centre /= static_cast<double>(polygon.size());
    const Eigen::Vector2d away = p - centre;
    return away.norm() > 1e-12 ? Eigen::Vector2d(away.normalized()) : Eigen::Vector2d(1.0, 0.0);
  };
  for (const auto& polygon : polygons) {
    if (strictlyInside(start, polygon)) {
      start = exitPoint(start, outwards(start, polygon), polygon);
      head.push_back(start);
    }
    if (strictlyInside(end, polygon)) {
      end = exitPoint(end, outwards(end, polygon), polygon);
      tail.insert(tail.begin(), end);
    }
  }
  const auto clear = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    for (const auto& polygon : polygons) {
      if (segmentEntersPolygon(a, b, polygon)) return false;
    }
    return true;
  };
  std::vector<Eigen::Vector2d> nodes{start, end};
  for (const auto& polygon : polygons) {
    // Corners pushed out a hair, so that a route through them is not inside by rounding.
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& c : polygon) centre += c;
    centre /= static_cast<double>(polygon.size());
    for (const Eigen::Vector2d& c : polygon) {
      const Eigen::Vector2d out = c + 1e-6 * (c - centre).normalized();
      bool free = true;
      for (const auto& other : polygons) free = free && !strictlyInside(out, other);
      if (free) nodes.push_back(out);
    }
  }
  // Dijkstra from node 0 to node 1 over the visible pairs.
  const std::size_t count = nodes.size();
  std::vector<double> cost(count, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> previous(count, count);
  std::vector<bool> done(count, false);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  cost[0] = 0.0;
  queue.push({0.0, 0});
  while (!queue.empty()) {
    const auto [c, i] = queue.top();
    queue.pop();
    if (done[i]) continue;
    done[i] = true;
    if (i == 1) break;
    for (std::size_t j = 0; j < count; ++j) {
      if (done[j]) continue;
      const double next = c + (nodes[j] - nodes[i]).norm();
      if (next < cost[j] && clear(nodes[i], nodes[j])) {
        cost[j] = next;
        previous[j] = i;
        queue.push({next, j});
      }
    }
  }
  std::vector<Eigen::Vector2d> middle;
  if (previous[1] == count) {
    middle = {start, end};  // no way round (the grown footprints close it off): straight
  } else {
    for (std::size_t i = 1; i != count; i = previous[i]) middle.push_back(nodes[i]);
    std::reverse(middle.begin(), middle.end());
  }
  std::vector<Eigen::Vector2d> route = head;
  for (const Eigen::Vector2d& p : middle) {
    if ((p - route.back()).norm() > 1e-9) route.push_back(p);
  }
  for (const Eigen::Vector2d& p : tail) {
    if ((p - route.back()).norm() > 1e-9) route.push_back(p);
  }
  return route;
}

}  // namespace dnmpc
