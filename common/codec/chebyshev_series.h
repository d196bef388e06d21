// Chebyshev series on [-1, 1]: the basis of the Chebyshev codec.
#pragma once

#include <Eigen/Core>

#include "common/core/types.h"

namespace dnmpc {

using StateCoefficients = Eigen::Matrix<double, kStateSize, Eigen::Dynamic>;

// sum_m coefficients(:, m) T_m(tau) for every state at once, by Clenshaw's recurrence
// (stable for |tau| <= 1). Allocates nothing.
State evaluateChebyshevSeries(const StateCoefficients& coefficients, double tau);

// basis(k, m) = T_m(tau(k)): the least-squares design matrix, tau.size() x coefficient_count.
void chebyshevBasis(const Eigen::Ref<const Eigen::VectorXd>& tau, int coefficient_count,
                    Eigen::MatrixXd* basis);

}  // namespace dnmpc
