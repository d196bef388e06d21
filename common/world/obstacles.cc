#include "common/world/obstacles.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dnmpc {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// +1 for counter-clockwise corners, -1 for clockwise.
double orientation(const std::vector<Eigen::Vector2d>& corners) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    twice_area += cross(corners[i], corners[(i + 1) % corners.size()]);
  }
  return twice_area >= 0.0 ? 1.0 : -1.0;
}

// Edge i runs from corner i to corner i + 1; its outward unit normal.
Eigen::Vector2d outwardNormal(const std::vector<Eigen::Vector2d>& corners, std::size_t i,
                              double sense) {
  const Eigen::Vector2d edge = corners[(i + 1) % corners.size()] - corners[i];
  return sense * Eigen::Vector2d(edge.y(), -edge.x()).normalized();
}

std::string polygonProblem(const std::vector<Eigen::Vector2d>& corners, const char* what) {
  std::ostringstream message;
  if (corners.size() < 3) {
    message << what << " needs at least 3 corners, has " << corners.size();
    return message.str();
  }
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!corners[i].allFinite()) {
      message << what << ": corner " << i << " is not finite";
      return message.str();
    }
    if ((corners[(i + 1) % corners.size()] - corners[i]).norm() < 1e-9) {
      message << what << ": corners " << i << " and " << (i + 1) % corners.size() << " coincide";
      return message.str();
    }
  }
  // Convex and simple: every turn the same way, and once round in all.
  double turning = 0.0;
  double sign = 0.0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d a = corners[(i + 1) % corners.size()] - corners[i];
    const Eigen::Vector2d b = corners[(i + 2) % corners.size()] - corners[(i + 1) % corners.size()];
    const double turn = cross(a, b);
    if (std::abs(turn) <= 1e-12 * a.norm() * b.norm()) {
      message << what << ": corners " << i << ", " << (i + 1) % corners.size() << " and "
              << (i + 2) % corners.size() << " lie on one line (leave the middle one out)";
      return message.str();
    }
    if (sign == 0.0) sign = turn > 0.0 ? 1.0 : -1.0;
    if (turn * sign < 0.0) {
      message << what << " is not convex: it turns the other way at corner "
              << (i + 1) % corners.size();
      return message.str();
    }
    turning += std::atan2(turn, a.dot(b));
  }
  if (std::abs(std::abs(turning) - 2.0 * kPi) > 1e-6) {
    message << what << " is not a simple polygon: its edges wind round "
            << std::lround(std::abs(turning) / (2.0 * kPi)) << " times";
    return message.str();
  }
  return "";
}

std::string bandProblem(double floor_m, double ceiling_m, const char* what) {
  if (std::isnan(floor_m) || std::isnan(ceiling_m) || !(floor_m < ceiling_m)) {
    std::ostringstream message;
    message << what << ": the floor (" << floor_m << " m) must lie below the ceiling ("
            << ceiling_m << " m)";
    return message.str();
  }
  return "";
}

// The footprint's signed distance from a planar point, and its nearest point when outside.
double footprintDistance(const Obstacle& o, const Eigen::Vector2d& p, Eigen::Vector2d* nearest,
                         Eigen::Vector2d* inside_normal, double* inside_offset) {
  if (o.shape == Obstacle::Shape::kDisc) {
    const Eigen::Vector2d away = p - o.centre_m;
    const double r = away.norm();
    const Eigen::Vector2d n = r > 1e-12 ? Eigen::Vector2d(away / r) : Eigen::Vector2d(1.0, 0.0);
    *nearest = o.centre_m + o.radius_m * n;
    *inside_normal = n;
    *inside_offset = n.dot(o.centre_m) + o.radius_m;
    return r - o.radius_m;
  }
  const std::vector<Eigen::Vector2d>& c = o.corners_m;
  const double sense = orientation(c);
  double deepest = -std::numeric_limits<double>::infinity();  // the largest face distance
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector2d n = outwardNormal(c, i, sense);
    const double d = n.dot(p - c[i]);
    if (d > deepest) {
      deepest = d;
      *inside_normal = n;
      *inside_offset = n.dot(c[i]);
    }
  }
  if (deepest <= 0.0) {
    *nearest = p;
    return deepest;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector2d a = c[i];
    const Eigen::Vector2d edge = c[(i + 1) % c.size()] - a;
    const double t = std::clamp((p - a).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d q = a + t * edge;
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      *nearest = q;
    }
  }
  return best;
}

void checkPosition(const Eigen::VectorXd& p) {
  if ((p.size() != 2 && p.size() != 3) || !p.allFinite()) {
    throw std::invalid_argument("obstacles: a position must be finite with 2 or 3 components");
  }
}

}  // namespace

Obstacle Obstacle::disc(const Eigen::Vector2d& centre_m, double radius_m) {
  Obstacle o;
  o.shape = Shape::kDisc;
  o.centre_m = centre_m;
  o.radius_m = radius_m;
  return o;
}

Obstacle Obstacle::polygon(std::vector<Eigen::Vector2d> corners_m) {
  Obstacle o;
  o.shape = Shape::kPolygon;
  o.corners_m = std::move(corners_m);
  return o;
}

Obstacle Obstacle::box(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
  Obstacle o = polygon({{min_m.x(), min_m.y()}, {max_m.x(), min_m.y()}, {max_m.x(), max_m.y()},
                        {min_m.x(), max_m.y()}});
  o.floor_m = min_m.z();
  o.ceiling_m = max_m.z();
  return o;
}

std::string obstacleProblem(const Obstacle& o) {
  if (o.shape == Obstacle::Shape::kDisc) {
    if (!o.centre_m.allFinite()) return "disc: the centre is not finite";
    if (!(o.radius_m > 0.0) || !std::isfinite(o.radius_m)) {
      std::ostringstream message;
      message << "disc: the radius must be a finite number > 0 m, found " << o.radius_m;
      return message.str();
    }
  } else {
    const std::string problem = polygonProblem(o.corners_m, "polygon");
    if (!problem.empty()) return problem;
  }
  return bandProblem(o.floor_m, o.ceiling_m, "obstacle");
}

std::string areaProblem(const OperatingArea& area) {
  if (!area.corners_m.empty()) {
    const std::string problem = polygonProblem(area.corners_m, "operating area");
    if (!problem.empty()) return problem;
  }
  return bandProblem(area.floor_m, area.ceiling_m, "operating area");
}

double signedDistance(const Obstacle& o, const Eigen::VectorXd& p) {
  checkPosition(p);
  Eigen::Vector2d nearest, inside_normal;
  double inside_offset = 0.0;
  const double planar = footprintDistance(o, p.head<2>(), &nearest, &inside_normal, &inside_offset);
  if (p.size() == 2) return planar;
  const double z = p(2);
  const double vertical = std::max(o.floor_m - z, z - o.ceiling_m);  // > 0 outside the band
  if (planar <= 0.0 && vertical <= 0.0) return std::max(planar, vertical);
  const double dz = vertical > 0.0 ? vertical : 0.0;
  const double dxy = planar > 0.0 ? planar : 0.0;
  return std::hypot(dxy, dz);
}

WorldHalfSpace obstacleHalfSpace(const Obstacle& o, const Eigen::VectorXd& p, double margin_m) {
  checkPosition(p);
  const int d = static_cast<int>(p.size());
  Eigen::Vector2d nearest, inside_normal;
  double inside_offset = 0.0;
  const double planar = footprintDistance(o, p.head<2>(), &nearest, &inside_normal, &inside_offset);
  WorldHalfSpace h{Eigen::VectorXd::Zero(d), 0.0};
  const double z = d == 3 ? p(2) : 0.0;
  const double vertical = d == 3 ? std::max(o.floor_m - z, z - o.ceiling_m)
                                 : -std::numeric_limits<double>::infinity();
  if (planar <= 1e-9 && vertical <= 1e-9) {
    // Inside (or on the surface): the face the position is least deep behind.
    if (planar >= vertical) {
      h.normal.head<2>() = inside_normal;
      h.lower = inside_offset + margin_m;
    } else if (z - o.ceiling_m >= o.floor_m - z) {
      h.normal(2) = 1.0;
      h.lower = o.ceiling_m + margin_m;
    } else {
      h.normal(2) = -1.0;
      h.lower = -o.floor_m + margin_m;
    }
    return h;
  }
  Eigen::VectorXd q(d);
  q.head<2>() = planar > 0.0 ? nearest : Eigen::Vector2d(p.head<2>());
  if (d == 3) q(2) = std::clamp(z, o.floor_m, o.ceiling_m);
  h.normal = (p - q).normalized();
  h.lower = h.normal.dot(q) + margin_m;
  return h;
}

std::vector<WorldHalfSpace> areaHalfSpaces(const OperatingArea& area, int dimension,
                                           double margin_m) {
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument("areaHalfSpaces: the dimension must be 2 or 3");
  }
  std::vector<WorldHalfSpace> faces;
  const std::vector<Eigen::Vector2d>& c = area.corners_m;
  const double sense = c.empty() ? 1.0 : orientation(c);
  for (std::size_t i = 0; i < c.size(); ++i) {
    WorldHalfSpace h{Eigen::VectorXd::Zero(dimension), 0.0};
    const Eigen::Vector2d n = outwardNormal(c, i, sense);
    h.normal.head<2>() = -n;
    h.lower = -n.dot(c[i]) + margin_m;
    faces.push_back(h);
  }
  if (dimension == 3) {
    if (std::isfinite(area.floor_m)) {
      WorldHalfSpace h{Eigen::VectorXd::Zero(3), area.floor_m + margin_m};
      h.normal(2) = 1.0;
      faces.push_back(h);
    }
    if (std::isfinite(area.ceiling_m)) {
      WorldHalfSpace h{Eigen::VectorXd::Zero(3), -area.ceiling_m + margin_m};
      h.normal(2) = -1.0;
      faces.push_back(h);
    }
  }
  return faces;
}

double areaDistance(const OperatingArea& area, const Eigen::VectorXd& p) {
  checkPosition(p);
  double distance = std::numeric_limits<double>::infinity();
  for (const WorldHalfSpace& h : areaHalfSpaces(area, static_cast<int>(p.size()), 0.0)) {
    distance = std::min(distance, h.normal.dot(p) - h.lower);
  }
  return distance;
}

}  // namespace dnmpc
