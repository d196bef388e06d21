#include "common/codec/chebyshev_series.h"

namespace dnmpc {

State evaluateChebyshevSeries(const StateCoefficients& coefficients, double tau) {
  // b_m = c_m + 2 tau b_{m+1} - b_{m+2};  f = c_0 + tau b_1 - b_2.
  State next = State::Zero();        // b_{m+1}
  State after_next = State::Zero();  // b_{m+2}
  for (Eigen::Index m = coefficients.cols() - 1; m >= 1; --m) {
    const State current = coefficients.col(m) + 2.0 * tau * next - after_next;
    after_next = next;
    next = current;
  }
  if (coefficients.cols() == 0) return State::Zero();
  return coefficients.col(0) + tau * next - after_next;
}

void chebyshevBasis(const Eigen::Ref<const Eigen::VectorXd>& tau, int coefficient_count,
                    Eigen::MatrixXd* basis) {
  basis->resize(tau.size(), coefficient_count);
  for (Eigen::Index k = 0; k < tau.size(); ++k) {
    double previous = 1.0;    // T_{m-1}
    double current = tau(k);  // T_m
    if (coefficient_count > 0) (*basis)(k, 0) = 1.0;
    if (coefficient_count > 1) (*basis)(k, 1) = current;
    for (int m = 2; m < coefficient_count; ++m) {
      const double following = 2.0 * tau(k) * current - previous;
      previous = current;
      current = following;
      (*basis)(k, m) = current;
    }
  }
}

}  // namespace dnmpc
