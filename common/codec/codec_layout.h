// What each codec puts in an EncodedTrajectory: the wire contract between the encoders and
// decodeTrajectory. Time within the window is normalised to tau = 2 t / (N_p T) - 1 in [-1, 1]
// (t = 0 at stamp_ns), which the receiver derives from the header: it costs no overhead floats.
// Headings are encoded unwrapped (continuous over the window), so the decoded heading may
// differ from the plan's by a multiple of 2 pi.
//
//  kNeuralNetwork  payload: the TanhNetwork parameters, 13 H + 6 floats (84 for H = 6), order in
//                  tanh_network.h. normalisation: 6 floats, a per-state linear trend (state
//                  units per unit tau); state_i(tau) = network_i(tau) + trend_i tau. Output
//                  scale and offset are folded into W2 and b2, so they need no floats.
//  kChebyshev      payload: 6 K floats, state-major: K coefficients of state 0, then state 1, ...
//                  state_i(tau) = sum_m c_{i,m} T_m(tau), 1 <= K <= N_p + 1. normalisation: none.
//  kRaw            payload: 6 (N_p + 1) floats, sample-major: the 6 states of sample 0, then
//                  sample 1, ... normalisation: none. Between samples, positions and heading are
//                  cubic Hermite with their rates (vx, vy, omega) as slopes, rates are linear.
#pragma once

namespace dnmpc {

inline constexpr int kNetworkTrendFloats = 6;

// The bounds of the payload and normalisation sequences in idl/dnmpc.idl (keep them equal):
// raw samples fit up to N_p = 681, the network up to its kMaxHiddenNeurons. decodeTrajectory
// refuses larger sequences, AgentCore a scenario whose codec would need more.
inline constexpr int kMaxPayloadFloats = 4096;
inline constexpr int kMaxNormalisationFloats = 64;

// tau of local time local_time_s in a window of duration_s.
inline double normalisedTime(double local_time_s, double duration_s) {
  return 2.0 * local_time_s / duration_s - 1.0;
}

}  // namespace dnmpc
