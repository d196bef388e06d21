// Eigen aliases shared by the whole core. State order is fixed project-wide:
//   x = (x_m, vx_mps, y_m, vy_mps, theta_rad, omega_radps),  u = (u_right_n, u_left_n).
// It matches the columns of trajectories.csv and the paper's Q = diag(1,1,10,1,10,1).
#pragma once

#include <Eigen/Core>

namespace dnmpc {

inline constexpr int kStateSize = 6;
inline constexpr int kInputSize = 2;

// Indices into a State.
enum StateIndex : int { kX = 0, kVx = 1, kY = 2, kVy = 3, kTheta = 4, kOmega = 5 };
// Indices into an Input.
enum InputIndex : int { kRight = 0, kLeft = 1 };

using State = Eigen::Matrix<double, kStateSize, 1>;
using Input = Eigen::Matrix<double, kInputSize, 1>;
using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;
using InputMatrix = Eigen::Matrix<double, kStateSize, kInputSize>;
using GainMatrix = Eigen::Matrix<double, kInputSize, kStateSize>;
using InputWeight = Eigen::Matrix<double, kInputSize, kInputSize>;
using Vector2 = Eigen::Vector2d;

// A sampled trajectory: column k is the state at t0 + k * sample_time.
using StateSamples = Eigen::Matrix<double, kStateSize, Eigen::Dynamic>;
using InputSamples = Eigen::Matrix<double, kInputSize, Eigen::Dynamic>;

}  // namespace dnmpc
