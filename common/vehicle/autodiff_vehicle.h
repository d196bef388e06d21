// A Vehicle whose derivatives come from automatic differentiation of its continuous dynamics,
// written once, templated on the scalar. A model supplies a Dynamics type:
//
//   struct MyDynamics {
//     static constexpr int kStates = 4, kInputs = 2, kPathConstraints = 0;
//     template <typename S> Eigen::Matrix<S, kStates, 1> derivative(
//         const Eigen::Matrix<S, kStates, 1>& x, const Eigen::Matrix<S, kInputs, 1>& u) const;
//     // only when kPathConstraints > 0:
//     template <typename S> Eigen::Matrix<S, kPathConstraints, 1> path(x, u) const;
//   };
//
// and derives from AutodiffVehicle<MyDynamics> for the rest (description, bounds, cruise).
// The step is one classical RK4 step (zero-order hold on u); its Jacobians come from Eigen's
// forward-mode AutoDiffScalar and its second derivatives from SecondOrder (core/second_order.h),
// both through the same code that computes its values.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "common/core/second_order.h"
#include "common/vehicle/vehicle.h"

namespace dnmpc {

template <typename Dynamics, typename Scalar>
Eigen::Matrix<Scalar, Dynamics::kStates, 1> rk4Step(
    const Dynamics& dynamics, const Eigen::Matrix<Scalar, Dynamics::kStates, 1>& x,
    const Eigen::Matrix<Scalar, Dynamics::kInputs, 1>& u, double h) {
  using StateT = Eigen::Matrix<Scalar, Dynamics::kStates, 1>;
  // The stage weights are plain doubles: a constant as a dual number would carry a zero
  // gradient and Hessian through every product (most of the second-order work).
  const StateT k1 = dynamics.derivative(x, u);
  const StateT x2 = x + k1 * (0.5 * h);
  const StateT k2 = dynamics.derivative(x2, u);
  const StateT x3 = x + k2 * (0.5 * h);
  const StateT k3 = dynamics.derivative(x3, u);
  const StateT x4 = x + k3 * h;
  const StateT k4 = dynamics.derivative(x4, u);
  return x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
}

template <typename Dynamics>
class AutodiffVehicle : public Vehicle {
 public:
  static constexpr int kStates = Dynamics::kStates;
  static constexpr int kInputs = Dynamics::kInputs;
  static constexpr int kPath = Dynamics::kPathConstraints;
  static constexpr int kZ = kStates + kInputs;
  using StateT = Eigen::Matrix<double, kStates, 1>;
  using InputT = Eigen::Matrix<double, kInputs, 1>;

  AutodiffVehicle(const Dynamics& dynamics, double sample_time_s)
      : Vehicle(sample_time_s), dynamics_(dynamics) {
    // The path constraints' sparsity from their Jacobian at three fixed, generic points: an
    // entry nonzero at any of them.
    sparsity_.setConstant(kPath, kZ, false);
    for (int point = 1; point <= 3; ++point) {
      const Vector x = Vector::LinSpaced(kStates, 0.37 * point, -1.13 * point);
      const Vector u = Vector::LinSpaced(kInputs, 0.71 * point, 0.29 * point);
      Matrix jacobian;
      Vector values(kPath);
      AutodiffVehicle::pathConstraintsInto(x, u, values, &jacobian);
      sparsity_ = sparsity_.array() || (jacobian.array() != 0.0);
    }
  }

  const Dynamics& dynamics() const { return dynamics_; }

  Vector continuousDynamics(ConstRef x, ConstRef u) const override {
    return dynamics_.derivative(StateT(x), InputT(u));
  }
  void integrateInto(ConstRef x, ConstRef u, double h, Eigen::Ref<Vector> next) const override {
    next = rk4Step<Dynamics, double>(dynamics_, StateT(x), InputT(u), h);
  }
  void stepInto(ConstRef x, ConstRef u, Eigen::Ref<Vector> value, Matrix* dfdx,
                Matrix* dfdu) const override {
    using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, kZ, 1>>;
    Eigen::Matrix<Ad, kStates, 1> xs;
    Eigen::Matrix<Ad, kInputs, 1> us;
    seed(x, u, &xs, &us);
    const Eigen::Matrix<Ad, kStates, 1> next = rk4Step<Dynamics, Ad>(dynamics_, xs, us, sampleTime());
    dfdx->resize(kStates, kStates);
    dfdu->resize(kStates, kInputs);
    for (int i = 0; i < kStates; ++i) {
      value(i) = next(i).value();
      dfdx->row(i) = next(i).derivatives().template head<kStates>().transpose();
      dfdu->row(i) = next(i).derivatives().template tail<kInputs>().transpose();
    }
  }
  void contractedStepHessian(ConstRef x, ConstRef u, ConstRef weights,
                             Matrix* hessian) const override {
    using Dual = SecondOrder<kZ>;
    Eigen::Matrix<Dual, kStates, 1> xs;
    Eigen::Matrix<Dual, kInputs, 1> us;
    seedSecondOrder(x, u, &xs, &us);
    const Eigen::Matrix<Dual, kStates, 1> next =
        rk4Step<Dynamics, Dual>(dynamics_, xs, us, sampleTime());
    hessian->setZero(kZ, kZ);
    for (int i = 0; i < kStates; ++i) hessian->noalias() += weights(i) * next(i).hessian;
  }

  int pathConstraintCount() const override { return kPath; }
  void pathConstraintsInto(ConstRef x, ConstRef u, Eigen::Ref<Vector> value,
                           Matrix* jacobian) const override {
    if constexpr (kPath == 0) {
      (void)x, (void)u, (void)value;
      if (jacobian != nullptr) jacobian->resize(0, kZ);
    } else {
      using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, kZ, 1>>;
      Eigen::Matrix<Ad, kStates, 1> xs;
      Eigen::Matrix<Ad, kInputs, 1> us;
      seed(x, u, &xs, &us);
      const Eigen::Matrix<Ad, kPath, 1> c = dynamics_.path(xs, us);
      if (jacobian != nullptr) jacobian->resize(kPath, kZ);
      for (int i = 0; i < kPath; ++i) {
        value(i) = c(i).value();
        if (jacobian != nullptr) jacobian->row(i) = c(i).derivatives().transpose();
      }
    }
  }
  const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& pathConstraintSparsity()
      const override {
    return sparsity_;
  }
  void contractedPathHessian(ConstRef x, ConstRef u, ConstRef weights,
                             Matrix* hessian) const override {
    hessian->setZero(kZ, kZ);
    if constexpr (kPath > 0) {
      using Dual = SecondOrder<kZ>;
      Eigen::Matrix<Dual, kStates, 1> xs;
      Eigen::Matrix<Dual, kInputs, 1> us;
      seedSecondOrder(x, u, &xs, &us);
      const Eigen::Matrix<Dual, kPath, 1> c = dynamics_.path(xs, us);
      for (int i = 0; i < kPath; ++i) hessian->noalias() += weights(i) * c(i).hessian;
    }
  }

 private:
  template <typename Ad>
  static void seed(ConstRef x, ConstRef u, Eigen::Matrix<Ad, kStates, 1>* xs,
                   Eigen::Matrix<Ad, kInputs, 1>* us) {
    for (int i = 0; i < kStates; ++i) (*xs)(i) = Ad(x(i), kZ, i);
    for (int i = 0; i < kInputs; ++i) (*us)(i) = Ad(u(i), kZ, kStates + i);
  }
  template <typename Dual>
  static void seedSecondOrder(ConstRef x, ConstRef u, Eigen::Matrix<Dual, kStates, 1>* xs,
                              Eigen::Matrix<Dual, kInputs, 1>* us) {
    for (int i = 0; i < kStates; ++i) (*xs)(i) = Dual::variable(x(i), i);
    for (int i = 0; i < kInputs; ++i) (*us)(i) = Dual::variable(u(i), kStates + i);
  }

  Dynamics dynamics_;
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> sparsity_;
};

}  // namespace dnmpc
