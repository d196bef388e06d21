// Codec (a): the paper's network (tanh_network.h), trained on every plan by Levenberg-Marquardt
// (tanh_projection_fit.h), warm-started from the previous plan's weights. Layout and the linear
// trend carried as overhead: codec_layout.h.
//
// Warm start: consecutive plans cover windows shifted by one step, so the previous hidden layer
// is first re-expressed in the new window's normalised time (tau_old = s tau_new + c gives
// a' = s a, b' = b + c a): the same functions of absolute time, a far better start than the raw
// weights. Fallback: when the warm fit leaves a position RMS above fallback_position_rms_m, cold
// fits from deterministic initialisations run with fallback_iterations and the best fit wins.
// The first plan an encoder sees gets the cold fits directly (not counted as a fallback).
#pragma once

#include "common/codec/tanh_projection_fit.h"
#include "common/codec/trajectory_encoder.h"

namespace dnmpc {

struct NeuralNetworkEncoderOptions {
  int hidden_neurons = 6;                 // H; 6 gives the paper's 84 weights and biases
  int max_iterations = 30;                // LM iterations of the warm-started fit
  int fallback_iterations = 120;          // LM iterations of each cold fit
  double fallback_position_rms_m = 0.02;  // warm fits worse than this trigger the fallback
  bool warm_start = true;                 // false: every plan gets the cold fits (benchmarks)
  double ridge = 1e-8;                    // see TanhProjectionFit
  // A neuron's transition (tanh from -0.76 to 0.76) spans at least this many sample steps:
  // caps |a_j| at N_p / min_transition_steps, so no neuron is a step hidden between samples.
  double min_transition_steps = 2.0;
  // Weights of the squared residual per state (x, vx, y, vy, theta, omega) in SI units. The six
  // outputs share one hidden layer; positions matter most to the receivers (collision
  // potential, formation error), and de-weighting the rates, whose kinks at input changes eat
  // hidden capacity, halved the p95 position error on the benchmark plans for a velocity RMS
  // p95 of 0.085 instead of 0.064 m/s (rates weighted 0.1).
  State state_weights = (State() << 1.0, 0.01, 1.0, 0.01, 1.0, 0.01).finished();
};

class NeuralNetworkEncoder final : public TrajectoryEncoder {
 public:
  // Throws std::invalid_argument unless 1 <= hidden_neurons <= kMaxHiddenNeurons and the
  // iteration counts are in 1..100000.
  explicit NeuralNetworkEncoder(const NeuralNetworkEncoderOptions& options = {});

  CodecKind kind() const override { return CodecKind::kNeuralNetwork; }
  EncodedTrajectory encode(const PlannedTrajectory& plan, EncodeStats* stats = nullptr) override;

  const NeuralNetworkEncoderOptions& options() const { return options_; }
  // Forgets the previous weights: the next plan gets a cold fit.
  void reset() { has_previous_ = false; }

 private:
  // Runs the cold fits from the deterministic initialisations; leaves the best in best_theta_.
  TanhProjectionFit::Result coldFit(int* iterations);

  NeuralNetworkEncoderOptions options_;
  TanhProjectionFit fit_;
  // The previous plan's hidden layer and the window it was fitted on.
  bool has_previous_ = false;
  Eigen::VectorXd previous_theta_;
  std::int64_t previous_stamp_ns_ = 0;
  double previous_duration_s_ = 0.0;
  // Workspace.
  StateSamples unwrapped_;
  Eigen::MatrixXd targets_;  // the plan's samples minus target_mean_
  State target_mean_ = State::Zero();
  Eigen::VectorXd tau_;
  Eigen::VectorXd theta_, best_theta_, warm_theta_;
  Eigen::VectorXd input_weight_share_;  // W1(j, k) for every k
  Eigen::MatrixXd coefficients_;
  Eigen::VectorXd parameters_;
};

}  // namespace dnmpc
