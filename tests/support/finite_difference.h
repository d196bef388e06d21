// Central finite differences for derivative tests (STYLE.md 6: every derivative is checked).
#pragma once

#include <Eigen/Core>
#include <functional>

namespace dnmpc::testing {

// Jacobian of f: R^n -> R^m at x by central differences with step h.
inline Eigen::MatrixXd numericalJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jacobian(f0.size(), x.size());
  Eigen::VectorXd xp = x;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double step = h * (1.0 + std::abs(x(j)));
    xp(j) = x(j) + step;
    const Eigen::VectorXd fp = f(xp);
    xp(j) = x(j) - step;
    const Eigen::VectorXd fm = f(xp);
    xp(j) = x(j);
    jacobian.col(j) = (fp - fm) / (2.0 * step);
  }
  return jacobian;
}

// Gradient of a scalar function.
inline Eigen::VectorXd numericalGradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                         const Eigen::VectorXd& x, double h = 1e-6) {
  return numericalJacobian(
             [&](const Eigen::VectorXd& y) { return Eigen::VectorXd::Constant(1, f(y)); }, x, h)
      .transpose();
}

// Hessian of a scalar function from central differences of its analytic gradient.
inline Eigen::MatrixXd numericalHessian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& gradient,
    const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::MatrixXd hessian = numericalJacobian(gradient, x, h);
  return 0.5 * (hessian + hessian.transpose());
}

}  // namespace dnmpc::testing
