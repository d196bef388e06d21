#include "common/core/vehicle_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {

VehicleModel::VehicleModel(const VehicleParameters& parameters, double sample_time_s)
    : parameters_(parameters), sample_time_s_(sample_time_s) {
  if (!(sample_time_s > 0.0)) {
    throw std::invalid_argument("VehicleModel: sample_time_s must be > 0, got " +
                                std::to_string(sample_time_s));
  }
  if (!(parameters.mass_kg > 0.0) || !(parameters.yaw_inertia_kgm2 > 0.0) ||
      !(parameters.linear_damping_nspm >= 0.0) || !(parameters.yaw_damping_nmsprad >= 0.0) ||
      !(parameters.thruster_arm_m > 0.0)) {
    throw std::invalid_argument(
        "VehicleModel: mass_kg, yaw_inertia_kgm2 and thruster_arm_m must be > 0 and the "
        "dampings >= 0");
  }
}

State VehicleModel::continuousDynamics(const State& x, const Input& u) const {
  return continuousDynamicsT<double>(parameters_, x, u);
}

void VehicleModel::continuousJacobians(const State& x, const Input& u, StateMatrix* dfdx,
                                       InputMatrix* dfdu) const {
  const VehicleParameters& p = parameters_;
  const double thrust = u(kRight) + u(kLeft);
  const double c = std::cos(x(kTheta));
  const double s = std::sin(x(kTheta));
  dfdx->setZero();
  (*dfdx)(kX, kVx) = 1.0;
  (*dfdx)(kVx, kVx) = -p.linear_damping_nspm / p.mass_kg;
  (*dfdx)(kVx, kTheta) = -thrust * s / p.mass_kg;
  (*dfdx)(kY, kVy) = 1.0;
  (*dfdx)(kVy, kVy) = -p.linear_damping_nspm / p.mass_kg;
  (*dfdx)(kVy, kTheta) = thrust * c / p.mass_kg;
  (*dfdx)(kTheta, kOmega) = 1.0;
  (*dfdx)(kOmega, kOmega) = -p.yaw_damping_nmsprad / p.yaw_inertia_kgm2;
  dfdu->setZero();
  (*dfdu)(kVx, kRight) = (*dfdu)(kVx, kLeft) = c / p.mass_kg;
  (*dfdu)(kVy, kRight) = (*dfdu)(kVy, kLeft) = s / p.mass_kg;
  (*dfdu)(kOmega, kRight) = p.thruster_arm_m / p.yaw_inertia_kgm2;
  (*dfdu)(kOmega, kLeft) = -p.thruster_arm_m / p.yaw_inertia_kgm2;
}

State VehicleModel::step(const State& x, const Input& u) const {
  return rk4StepT<double>(parameters_, x, u, sample_time_s_);
}

State VehicleModel::predict(const State& x, const Input& u, double duration_s) const {
  if (!(duration_s > 0.0)) return x;
  const int pieces = static_cast<int>(std::ceil(duration_s / sample_time_s_ - 1e-9));
  const double h = duration_s / pieces;
  State state = x;
  for (int k = 0; k < pieces; ++k) state = rk4StepT<double>(parameters_, state, u, h);
  return state;
}

State VehicleModel::step(const State& x, const Input& u, StateMatrix* dFdx,
                         InputMatrix* dFdu) const {
  const double h = sample_time_s_;
  StateMatrix fx;
  InputMatrix fu;
  // Stage i: k_i = f(x_i, u), dk_i = fx(x_i) dx_i + fu(x_i) du, dx_i = dx + c_i h dk_{i-1}.
  const State k1 = continuousDynamics(x, u);
  continuousJacobians(x, u, &fx, &fu);
  const StateMatrix a1 = fx;
  const InputMatrix b1 = fu;

  const State x2 = x + 0.5 * h * k1;
  const State k2 = continuousDynamics(x2, u);
  continuousJacobians(x2, u, &fx, &fu);
  StateMatrix a2 = fx;
  a2.noalias() += 0.5 * h * fx * a1;
  InputMatrix b2 = fu;
  b2.noalias() += 0.5 * h * fx * b1;

  const State x3 = x + 0.5 * h * k2;
  const State k3 = continuousDynamics(x3, u);
  continuousJacobians(x3, u, &fx, &fu);
  StateMatrix a3 = fx;
  a3.noalias() += 0.5 * h * fx * a2;
  InputMatrix b3 = fu;
  b3.noalias() += 0.5 * h * fx * b2;

  const State x4 = x + h * k3;
  const State k4 = continuousDynamics(x4, u);
  continuousJacobians(x4, u, &fx, &fu);
  StateMatrix a4 = fx;
  a4.noalias() += h * fx * a3;
  InputMatrix b4 = fu;
  b4.noalias() += h * fx * b3;

  *dFdx = StateMatrix::Identity() + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  *dFdu = (h / 6.0) * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

Input VehicleModel::cruiseInput(double speed_mps) const {
  const double each = 0.5 * parameters_.linear_damping_nspm * speed_mps;
  return Input(each, each);
}

double VehicleModel::steadySpeed(double thrust_per_thruster_n) const {
  return 2.0 * thrust_per_thruster_n / parameters_.linear_damping_nspm;
}

}  // namespace dnmpc
