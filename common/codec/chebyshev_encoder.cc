#include "common/codec/chebyshev_encoder.h"

#include <Eigen/QR>
#include <chrono>
#include <stdexcept>
#include <string>

#include "common/codec/chebyshev_series.h"
#include "common/codec/codec_layout.h"
#include "common/codec/encode_support.h"

namespace dnmpc {

ChebyshevEncoder::ChebyshevEncoder(int coefficients_per_state)
    : coefficients_per_state_(coefficients_per_state) {
  if (coefficients_per_state < 1 || coefficients_per_state > kMaxHorizonSteps + 1) {
    throw std::invalid_argument("codec.chebyshev_coefficients must be in 1.." +
                                std::to_string(kMaxHorizonSteps + 1) + ", got " +
                                std::to_string(coefficients_per_state));
  }
}

EncodedTrajectory ChebyshevEncoder::encode(const PlannedTrajectory& plan, EncodeStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  codec_internal::validatePlan(plan, "chebyshev");
  const Eigen::Index samples = plan.states.cols();
  if (samples < coefficients_per_state_) {
    throw std::invalid_argument("chebyshev encoder: the plan has " + std::to_string(samples) +
                                " samples, fewer than codec.chebyshev_coefficients = " +
                                std::to_string(coefficients_per_state_) +
                                " (the least-squares fit needs at least as many)");
  }
  if (pseudo_inverse_.cols() != samples) {
    // Sample times are equispaced in tau whatever T is, so only the sample count matters.
    const double duration = static_cast<double>(samples - 1);
    Eigen::VectorXd tau(samples);
    for (Eigen::Index k = 0; k < samples; ++k)
      tau(k) = normalisedTime(static_cast<double>(k), duration);
    Eigen::MatrixXd basis;
    chebyshevBasis(tau, coefficients_per_state_, &basis);
    pseudo_inverse_ =
        basis.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(samples, samples));
  }
  codec_internal::unwrapHeading(plan.states, &unwrapped_);
  coefficients_.resize(kStateSize, coefficients_per_state_);
  coefficients_.noalias() = unwrapped_ * pseudo_inverse_.transpose();

  EncodedTrajectory encoded = codec_internal::encodedHeader(plan, CodecKind::kChebyshev);
  encoded.payload.resize(static_cast<std::size_t>(kStateSize * coefficients_per_state_));
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, kStateSize>>(
      encoded.payload.data(), coefficients_per_state_, kStateSize) =
      coefficients_.transpose().cast<float>();
  EncodeStats local_stats;
  codec_internal::finishEncode(plan, &encoded, &local_stats);
  local_stats.fit_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats != nullptr) *stats = local_stats;
  return encoded;
}

}  // namespace dnmpc
