#include "common/core/model_derivatives.h"

#include <cmath>

#include "common/core/second_order.h"

namespace dnmpc {
namespace {

// An affine function of four seeds: its value and its (constant) gradient.
struct Affine4 {
  double value = 0.0;
  Eigen::Vector4d gradient = Eigen::Vector4d::Zero();
};

Affine4 operator+(const Affine4& a, const Affine4& b) {
  return {a.value + b.value, a.gradient + b.gradient};
}
Affine4 operator*(double c, const Affine4& a) { return {c * a.value, c * a.gradient}; }

Affine4 seed(double value, int index) {
  Affine4 a;
  a.value = value;
  a.gradient(index) = 1.0;
  return a;
}

constexpr double kStageFraction[3] = {0.5, 0.5, 1.0};  // x_{s+1} = x + c_s h k_s
constexpr double kStageWeight[4] = {1.0, 2.0, 2.0, 1.0};  // x+ = x + h/6 sum_s w_s k_s

}  // namespace

void contractedStepHessian(const VehicleModel& model, const State& x, const Input& u,
                           const State& weights, StateInputHessian* hessian) {
  const VehicleParameters& p = model.parameters();
  const double h = model.sampleTime();
  // Yaw channel, exactly affine in the seeds (theta, omega, u_R, u_L): the stage headings.
  const Affine4 theta = seed(x(kTheta), 0);
  const Affine4 omega = seed(x(kOmega), 1);
  const Affine4 torque =
      p.thruster_arm_m * (seed(u(kRight), 2) + (-1.0) * seed(u(kLeft), 3));
  Affine4 theta_s = theta;
  Affine4 omega_s = omega;
  Affine4 stage_heading[4];
  for (int s = 0; s < 4; ++s) {
    stage_heading[s] = theta_s;
    if (s == 3) break;
    const Affine4 theta_rate = omega_s;
    const Affine4 omega_rate =
        (1.0 / p.yaw_inertia_kgm2) * ((-p.yaw_damping_nmsprad) * omega_s + torque);
    theta_s = theta + (kStageFraction[s] * h) * theta_rate;
    omega_s = omega + (kStageFraction[s] * h) * omega_rate;
  }
  // Translational channel (x, vx; y, vy alike): how the step's position and velocity depend on
  // each stage's force term P_s (linear; the states' own values do not matter for it).
  // position_s / velocity_s: gradients over (P_1, .., P_4) of the stage's position and velocity.
  Eigen::Vector4d velocity_s = Eigen::Vector4d::Zero();
  Eigen::Vector4d position_out = Eigen::Vector4d::Zero();  // d x+ / d P_s
  Eigen::Vector4d velocity_out = Eigen::Vector4d::Zero();  // d vx+ / d P_s
  for (int s = 0; s < 4; ++s) {
    const Eigen::Vector4d position_rate = velocity_s;
    Eigen::Vector4d velocity_rate = (-p.linear_damping_nspm / p.mass_kg) * velocity_s;
    velocity_rate(s) += 1.0 / p.mass_kg;
    position_out += (h / 6.0 * kStageWeight[s]) * position_rate;
    velocity_out += (h / 6.0 * kStageWeight[s]) * velocity_rate;
    if (s < 3) velocity_s = (kStageFraction[s] * h) * velocity_rate;  // x_s's own part cancels
  }
  const double thrust = u(kRight) + u(kLeft);
  const Eigen::Vector4d thrust_gradient(0.0, 0.0, 1.0, 1.0);
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  for (int s = 0; s < 4; ++s) {
    const double alpha = weights(kX) * position_out(s) + weights(kVx) * velocity_out(s);
    const double beta = weights(kY) * position_out(s) + weights(kVy) * velocity_out(s);
    const double c = std::cos(stage_heading[s].value);
    const double sn = std::sin(stage_heading[s].value);
    const Eigen::Vector4d& a = stage_heading[s].gradient;
    // d2 (T cos theta_s) = -T cos a a' - sin (e a' + a e'), d2 (T sin theta_s) = -T sin a a' +
    // cos (e a' + a e'), e = dT/dz.
    const double curvature = -thrust * (alpha * c + beta * sn);
    const double cross = beta * c - alpha * sn;
    block.noalias() += curvature * a * a.transpose();
    block.noalias() += cross * (thrust_gradient * a.transpose() + a * thrust_gradient.transpose());
  }
  hessian->setZero();
  hessian->bottomRightCorner<4, 4>() = block;
}

void contractedStepHessianByDuals(const VehicleModel& model, const State& x, const Input& u,
                                  const State& weights, StateInputHessian* hessian) {
  using Scalar = SecondOrder<4>;  // seeds: theta, omega, u_R, u_L
  Eigen::Matrix<Scalar, kStateSize, 1> xs;
  for (int i = 0; i < kStateSize; ++i) xs(i) = Scalar(x(i));
  xs(kTheta) = Scalar::variable(x(kTheta), 0);
  xs(kOmega) = Scalar::variable(x(kOmega), 1);
  Eigen::Matrix<Scalar, kInputSize, 1> us;
  us(kRight) = Scalar::variable(u(kRight), 2);
  us(kLeft) = Scalar::variable(u(kLeft), 3);

  const Eigen::Matrix<Scalar, kStateSize, 1> next =
      rk4StepT<Scalar>(model.parameters(), xs, us, model.sampleTime());
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  for (int i = 0; i < kStateSize; ++i) block.noalias() += weights(i) * next(i).hessian;
  hessian->setZero();
  hessian->bottomRightCorner<4, 4>() = block;
}

}  // namespace dnmpc
