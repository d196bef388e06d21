#include "common/terminal/log_det_program.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dnmpc {
namespace {

// log det of a symmetric matrix, or nullopt-like false when it is not positive definite.
bool logDetIfPositive(const Eigen::MatrixXd& matrix, double* log_det) {
  const Eigen::LLT<Eigen::MatrixXd> cholesky(matrix);
  if (cholesky.info() != Eigen::Success) return false;
  const auto diagonal = cholesky.matrixLLT().diagonal();
  if (!(diagonal.minCoeff() > 0.0)) return false;
  *log_det = 2.0 * diagonal.array().log().sum();
  return std::isfinite(*log_det);
}

class BarrierFunction {
 public:
  explicit BarrierFunction(const LogDetProgram& program) : program_(program) {}

  // t (c' x - log det G) - sum log det F_j, +infinity outside the domain.
  double value(const Eigen::VectorXd& x, double t) const {
    double log_det = 0.0;
    if (!logDetIfPositive(program_.objective.evaluate(x), &log_det)) return kInfinity;
    double total = t * (program_.linear_cost.dot(x) - log_det);
    for (const AffineSymmetricMatrix& constraint : program_.constraints) {
      if (!logDetIfPositive(constraint.evaluate(x), &log_det)) return kInfinity;
      total -= log_det;
    }
    return total;
  }

  void derivatives(const Eigen::VectorXd& x, double t, Eigen::VectorXd* gradient,
                   Eigen::MatrixXd* hessian) const {
    *gradient = t * program_.linear_cost;
    hessian->setZero(program_.variable_count, program_.variable_count);
    addLogDetDerivatives(program_.objective, x, t, gradient, hessian);
    for (const AffineSymmetricMatrix& constraint : program_.constraints) {
      addLogDetDerivatives(constraint, x, 1.0, gradient, hessian);
    }
  }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  // Adds the derivatives of -weight * log det F(x).
  void addLogDetDerivatives(const AffineSymmetricMatrix& block, const Eigen::VectorXd& x,
                            double weight, Eigen::VectorXd* gradient,
                            Eigen::MatrixXd* hessian) const {
    const Eigen::LLT<Eigen::MatrixXd> cholesky(block.evaluate(x));
    const int n = program_.variable_count;
    std::vector<Eigen::MatrixXd> scaled(n);
    std::vector<bool> active(n, false);
    for (int i = 0; i < n; ++i) {
      if (block.coefficients[i].isZero(0.0)) continue;
      active[i] = true;
      // S_i = L^-1 F_i L^-T.
      Eigen::MatrixXd half = cholesky.matrixL().solve(block.coefficients[i]);
      scaled[i] = cholesky.matrixL().solve(half.transpose());
      (*gradient)(i) -= weight * scaled[i].trace();
    }
    for (int i = 0; i < n; ++i) {
      if (!active[i]) continue;
      for (int k = 0; k <= i; ++k) {
        if (!active[k]) continue;
        const double entry = weight * scaled[i].cwiseProduct(scaled[k].transpose()).sum();
        (*hessian)(i, k) += entry;
        if (k != i) (*hessian)(k, i) += entry;
      }
    }
  }

  const LogDetProgram& program_;
};

}  // namespace

AffineSymmetricMatrix::AffineSymmetricMatrix(int size, int variable_count)
    : constant(Eigen::MatrixXd::Zero(size, size)),
      coefficients(variable_count, Eigen::MatrixXd::Zero(size, size)) {}

Eigen::MatrixXd AffineSymmetricMatrix::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::MatrixXd value = constant;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (x(i) != 0.0) value += x(i) * coefficients[i];
  }
  return value;
}

LogDetResult solveLogDetProgram(const LogDetProgram& program, const Eigen::VectorXd& start,
                                const LogDetSettings& settings) {
  const BarrierFunction barrier(program);
  if (start.size() != program.variable_count || !std::isfinite(barrier.value(start, 1.0))) {
    throw std::invalid_argument("log-det program: the start point is not strictly feasible");
  }
  double constraint_size = 0.0;
  for (const AffineSymmetricMatrix& constraint : program.constraints) {
    constraint_size += static_cast<double>(constraint.constant.rows());
  }
  LogDetResult result;
  result.x = start;
  double t = settings.initial_barrier;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
  while (result.newton_steps < settings.max_newton_steps) {
    // Centering by Newton's method in its self-concordant form: damped steps 1 / (1 + lambda)
    // stay inside the domain and decrease the barrier by at least lambda - log(1 + lambda);
    // close to the centre full steps converge quadratically. No comparisons of barrier values
    // (which lose all precision at large t) are needed.
    for (int step = 0;
         step < settings.max_centering_steps && result.newton_steps < settings.max_newton_steps;
         ++step) {
      barrier.derivatives(result.x, t, &gradient, &hessian);
      const Eigen::LDLT<Eigen::MatrixXd> factor(hessian);
      const Eigen::VectorXd direction = -factor.solve(gradient);
      const double decrement_squared = std::max(0.0, -gradient.dot(direction));
      ++result.newton_steps;
      if (decrement_squared < 2.0 * settings.centering_tolerance) break;
      const double decrement = std::sqrt(decrement_squared);
      double length = decrement > 0.25 ? 1.0 / (1.0 + decrement) : 1.0;
      // Rounding can still put a full step outside; halve until strictly feasible.
      while (length > 1e-12 && !std::isfinite(barrier.value(result.x + length * direction, t))) {
        length *= 0.5;
      }
      if (length <= 1e-12) break;
      result.x += length * direction;
    }
    result.gap_bound = constraint_size / t;
    if (result.gap_bound < settings.gap_tolerance) {
      result.converged = true;
      break;
    }
    t *= settings.barrier_growth;
  }
  double log_det = 0.0;
  logDetIfPositive(program.objective.evaluate(result.x), &log_det);
  result.objective = program.linear_cost.dot(result.x) - log_det;
  return result;
}

}  // namespace dnmpc
