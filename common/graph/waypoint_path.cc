#include "common/graph/waypoint_path.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/core/angles.h"

namespace dnmpc {

WaypointPath::WaypointPath(std::vector<Vector2> waypoints_m, double cruise_speed_mps)
    : waypoints_m_(std::move(waypoints_m)), cruise_speed_mps_(cruise_speed_mps) {
  if (waypoints_m_.size() < 2) {
    throw std::invalid_argument("WaypointPath: expected at least two waypoints, got " +
                                std::to_string(waypoints_m_.size()));
  }
  if (!(std::isfinite(cruise_speed_mps_) && cruise_speed_mps_ > 0.0)) {
    throw std::invalid_argument("WaypointPath: cruise speed must be positive and finite, got " +
                                std::to_string(cruise_speed_mps_));
  }
  for (std::size_t k = 0; k < waypoints_m_.size(); ++k) {
    if (!waypoints_m_[k].allFinite()) {
      throw std::invalid_argument("WaypointPath: waypoint " + std::to_string(k) + " is not finite");
    }
  }
  cumulative_length_m_.push_back(0.0);
  for (std::size_t k = 0; k + 1 < waypoints_m_.size(); ++k) {
    const Vector2 step_m = waypoints_m_[k + 1] - waypoints_m_[k];
    const double length_m = step_m.norm();
    if (!(length_m > 0.0)) {
      throw std::invalid_argument("WaypointPath: waypoints " + std::to_string(k) + " and " +
                                  std::to_string(k + 1) +
                                  " are equal; consecutive waypoints "
                                  "must differ");
    }
    cumulative_length_m_.push_back(cumulative_length_m_.back() + length_m);
    segment_direction_.push_back(step_m / length_m);
    const double heading_rad = std::atan2(step_m.y(), step_m.x());
    segment_heading_rad_.push_back(segment_heading_rad_.empty()
                                       ? heading_rad
                                       : segment_heading_rad_.back() +
                                             wrapAngle(heading_rad - segment_heading_rad_.back()));
  }
}

int WaypointPath::segmentAt(double t_s) const {
  const double arc_m = cruise_speed_mps_ * t_s;
  const int last_segment = static_cast<int>(segment_direction_.size()) - 1;
  // First waypoint strictly beyond arc_m ends the current segment; corners go to the next one.
  const auto end =
      std::upper_bound(cumulative_length_m_.begin(), cumulative_length_m_.end(), arc_m);
  const int segment = static_cast<int>(end - cumulative_length_m_.begin()) - 1;
  return std::clamp(segment, 0, last_segment);
}

double WaypointPath::progressTime(const Vector2& position_m) const {
  const int last_segment = static_cast<int>(segment_direction_.size()) - 1;
  double best_distance = std::numeric_limits<double>::infinity();
  double best_arc_m = 0.0;
  for (int segment = 0; segment <= last_segment; ++segment) {
    const double length = cumulative_length_m_[segment + 1] - cumulative_length_m_[segment];
    double along = (position_m - waypoints_m_[segment]).dot(segment_direction_[segment]);
    const double low = segment == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double high = segment == last_segment ? std::numeric_limits<double>::infinity() : length;
    along = std::clamp(along, low, high);
    const double distance =
        (waypoints_m_[segment] + along * segment_direction_[segment] - position_m).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best_arc_m = cumulative_length_m_[segment] + along;
    }
  }
  return best_arc_m / cruise_speed_mps_;
}

State WaypointPath::referenceAt(double t_s) const {
  const int segment = segmentAt(t_s);
  const double along_m = cruise_speed_mps_ * t_s - cumulative_length_m_[segment];
  const Vector2& direction = segment_direction_[segment];
  const Vector2 position_m = waypoints_m_[segment] + along_m * direction;
  State reference;
  reference << position_m.x(), cruise_speed_mps_ * direction.x(), position_m.y(),
      cruise_speed_mps_ * direction.y(), segment_heading_rad_[segment], 0.0;
  return reference;
}

void WaypointPath::fillReference(double t0_s, double sample_time_s,
                                 Eigen::Ref<StateSamples> reference) const {
  for (Eigen::Index k = 0; k < reference.cols(); ++k) {
    reference.col(k) = referenceAt(t0_s + static_cast<double>(k) * sample_time_s);
  }
}

}  // namespace dnmpc
