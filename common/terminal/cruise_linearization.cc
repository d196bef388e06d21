#include "common/terminal/cruise_linearization.h"

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {

int controllabilityRank(const StateMatrix& A, const InputMatrix& B, double relative_tolerance) {
  Eigen::Matrix<double, kStateSize, kStateSize * kInputSize> kalman;
  InputMatrix power_times_b = B;
  for (int i = 0; i < kStateSize; ++i) {
    kalman.middleCols<kInputSize>(i * kInputSize) = power_times_b;
    power_times_b = A * power_times_b;
  }
  for (int row = 0; row < kStateSize; ++row) {
    const double row_norm = kalman.row(row).norm();
    if (row_norm > 0.0) kalman.row(row) /= row_norm;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, kStateSize, kStateSize * kInputSize>> svd(kalman);
  const auto& singular_values = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < singular_values.size(); ++i) {
    if (singular_values(i) > relative_tolerance * singular_values(0)) ++rank;
  }
  return rank;
}

CruiseLinearization linearizeAtCruise(const VehicleModel& model, double speed_mps) {
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) {
    throw std::invalid_argument(
        "terminal design: cruise_speed_mps must be > 0 (got " + std::to_string(speed_mps) +
        "): the hovercraft is underactuated and its linearisation at rest is not controllable "
        "sideways");
  }
  CruiseLinearization linearization;
  linearization.cruise_speed_mps = speed_mps;
  linearization.cruise_state = State::Zero();
  linearization.cruise_state(kVx) = speed_mps;
  linearization.cruise_input = model.cruiseInput(speed_mps);
  model.step(linearization.cruise_state, linearization.cruise_input, &linearization.A,
             &linearization.B);
  const int rank = controllabilityRank(linearization.A, linearization.B);
  if (rank < kStateSize) {
    throw std::invalid_argument("terminal design: the linearisation at cruise_speed_mps = " +
                                std::to_string(speed_mps) + " is not controllable (rank " +
                                std::to_string(rank) + " < 6); expected a larger cruise speed");
  }
  return linearization;
}

}  // namespace dnmpc
