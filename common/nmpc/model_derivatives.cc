#include "common/nmpc/model_derivatives.h"

#include "common/nmpc/second_order.h"

namespace dnmpc {

void contractedStepHessian(const VehicleModel& model, const State& x, const Input& u,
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
