#include "common/vehicle/vehicle.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {

Vehicle::Vehicle(double sample_time_s) : sample_time_s_(sample_time_s) {
  if (!(sample_time_s > 0.0) || !std::isfinite(sample_time_s)) {
    throw VehicleModelError("sample_time_s: expected a number > 0 [s], found " +
                            std::to_string(sample_time_s));
  }
}

Vehicle::Vector Vehicle::position(ConstRef x) const {
  const std::vector<int>& indices = description().position_indices;
  Vector p(static_cast<Eigen::Index>(indices.size()));
  for (std::size_t i = 0; i < indices.size(); ++i) p(static_cast<Eigen::Index>(i)) = x(indices[i]);
  return p;
}

Vehicle::Vector Vehicle::integrate(ConstRef x, ConstRef u, double h) const {
  Vector next(stateSize());
  integrateInto(x, u, h, next);
  return next;
}

Vehicle::Vector Vehicle::step(ConstRef x, ConstRef u, Matrix* dfdx, Matrix* dfdu) const {
  Vector next(stateSize());
  stepInto(x, u, next, dfdx, dfdu);
  return next;
}

Vehicle::Vector Vehicle::pathConstraints(ConstRef x, ConstRef u, Matrix* jacobian) const {
  Vector values(pathConstraintCount());
  pathConstraintsInto(x, u, values, jacobian);
  return values;
}

Vehicle::Vector Vehicle::predict(ConstRef x, ConstRef u, double duration_s) const {
  if (!(duration_s > 0.0)) return x;
  const int pieces = static_cast<int>(std::ceil(duration_s / sample_time_s_ - 1e-9));
  const double h = duration_s / pieces;
  Vector state = x;
  for (int k = 0; k < pieces; ++k) state = integrate(state, u, h);
  return state;
}

const BoxBounds& Vehicle::pathConstraintBounds() const {
  static const BoxBounds none{Vector(0), Vector(0)};
  return none;
}

void Vehicle::pathConstraintsInto(ConstRef, ConstRef, Eigen::Ref<Vector>, Matrix* jacobian) const {
  if (jacobian != nullptr) jacobian->resize(0, stateSize() + inputSize());
}

const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& Vehicle::pathConstraintSparsity()
    const {
  static const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> none(0, 0);
  return none;
}

void Vehicle::contractedPathHessian(ConstRef, ConstRef, ConstRef, Matrix* hessian) const {
  const int n = stateSize() + inputSize();
  hessian->setZero(n, n);
}

Vehicle::Vector Vehicle::feasibleInput(ConstRef, ConstRef u) const {
  const BoxBounds& box = inputBounds();
  return u.cwiseMax(box.lower).cwiseMin(box.upper);
}

}  // namespace dnmpc
