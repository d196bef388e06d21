#include "common/terminal/nonlinear_terminal_check.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/core/angles.h"

namespace dnmpc {
namespace {

constexpr int kBisectionSteps = 20;    // relative precision 2^-20 on the level
constexpr int kRefinedDirections = 4;  // boundary samples refined by local ascent
constexpr int kAscentIterations = 40;

// Unit directions, deterministic on every platform: mt19937_64's output is specified, the
// normal deviates come from a hand-written Box-Muller (std::normal_distribution is not).
std::vector<State> sampleDirections(int random_count) {
  std::vector<State> directions;
  directions.reserve(2 * kStateSize + random_count);
  for (int i = 0; i < kStateSize; ++i) {
    directions.push_back(State::Unit(i));
    directions.push_back(-State::Unit(i));
  }
  std::mt19937_64 generator(20240611u);
  const auto uniform = [&generator]() {
    return (static_cast<double>(generator() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  };
  for (int d = 0; d < random_count; ++d) {
    State z;
    for (int i = 0; i < kStateSize; i += 2) {
      const double radius = std::sqrt(-2.0 * std::log(uniform()));
      const double angle = 2.0 * kPi * uniform();
      z(i) = radius * std::cos(angle);
      z(i + 1) = radius * std::sin(angle);
    }
    directions.push_back(z.normalized());
  }
  return directions;
}

}  // namespace

double nonlinearTerminalResidual(const VehicleModel& model, const CruiseLinearization& cruise,
                                 const GainMatrix& K, const StateMatrix& terminal_weight,
                                 const StateMatrix& stage_weight, const InputWeight& R,
                                 const State& error) {
  const Input input_deviation = K * error;
  const State reference_next = model.step(cruise.cruise_state, cruise.cruise_input);
  State next_error =
      model.step(cruise.cruise_state + error, cruise.cruise_input + input_deviation) -
      reference_next;
  next_error(kTheta) = wrapAngle(next_error(kTheta));
  return next_error.dot(terminal_weight * next_error) - error.dot(terminal_weight * error) +
         error.dot(stage_weight * error) + input_deviation.dot(R * input_deviation);
}

NonlinearLevel nonlinearTerminalLevel(const VehicleModel& model, const CruiseLinearization& cruise,
                                      const GainMatrix& K, const StateMatrix& terminal_weight,
                                      const StateMatrix& stage_weight, const InputWeight& R,
                                      double linear_level, int direction_count, int shell_count) {
  if (direction_count < 0 || shell_count < 1 || !(linear_level > 0.0)) {
    throw std::invalid_argument(
        "nonlinear terminal check: expected direction_count >= 0, shell_count >= 1 and a "
        "positive level");
  }
  // e = sqrt(s a) L^-T z with Q_f = L L' lies on {e' Q_f e = s a} for |z| = 1.
  const StateMatrix whitening = StateMatrix(terminal_weight.llt().matrixL()).inverse().transpose();
  const std::vector<State> directions = sampleDirections(direction_count);
  std::vector<State> whitened;
  whitened.reserve(directions.size());
  for (const State& direction : directions) whitened.push_back(whitening * direction);
  const auto residualAt = [&](const State& error) {
    return nonlinearTerminalResidual(model, cruise, K, terminal_weight, stage_weight, R, error);
  };
  // Largest residual / a over the samples of {V <= a}; <= 0 passes. The remainder grows with
  // |e| faster than the slack, so the boundary shell decides: there the best few samples are
  // refined by projected gradient ascent on the sphere, since 6-D samples alone leave gaps.
  const auto worstAt = [&](double level) {
    double worst = -std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, int>> boundary;
    for (int shell = 1; shell <= shell_count; ++shell) {
      const double radius = std::sqrt(level * shell / shell_count);
      for (int d = 0; d < static_cast<int>(whitened.size()); ++d) {
        const double residual = residualAt(radius * whitened[d]);
        worst = std::max(worst, residual);
        if (shell == shell_count) boundary.emplace_back(residual, d);
      }
    }
    const int refined = std::min<int>(kRefinedDirections, static_cast<int>(boundary.size()));
    std::partial_sort(boundary.begin(), boundary.begin() + refined, boundary.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    const double radius = std::sqrt(level);
    for (int i = 0; i < refined; ++i) {
      State direction = directions[boundary[i].second];
      double value = boundary[i].first;
      double step = 0.1;
      for (int iteration = 0; iteration < kAscentIterations && step > 1e-6; ++iteration) {
        State gradient;
        for (int j = 0; j < kStateSize; ++j) {
          const State offset = 1e-6 * State::Unit(j);
          gradient(j) = (residualAt(radius * whitening * (direction + offset).normalized()) -
                         residualAt(radius * whitening * (direction - offset).normalized())) /
                        2e-6;
        }
        gradient -= gradient.dot(direction) * direction;  // tangent to the sphere
        if (gradient.norm() == 0.0) break;
        const State candidate = (direction + step * gradient.normalized()).normalized();
        const double candidate_value = residualAt(radius * whitening * candidate);
        if (candidate_value > value) {
          direction = candidate;
          value = candidate_value;
          step *= 1.5;
        } else {
          step *= 0.3;
        }
      }
      worst = std::max(worst, value);
    }
    return worst / level;
  };
  NonlinearLevel result;
  result.samples_per_level = shell_count * static_cast<int>(whitened.size());
  double worst = worstAt(linear_level);
  if (worst <= 0.0) {
    result.level = linear_level;
    result.worst_residual = worst;
    return result;
  }
  double passing = linear_level;
  double passing_worst = worst;
  while (passing_worst > 0.0) {
    passing *= 0.5;
    if (passing < 1e-12 * linear_level) {
      throw std::runtime_error(
          "nonlinear terminal check: the terminal condition fails even on a tiny set");
    }
    passing_worst = worstAt(passing);
  }
  double failing = std::min(2.0 * passing, linear_level);
  for (int step = 0; step < kBisectionSteps; ++step) {
    const double middle = 0.5 * (passing + failing);
    const double middle_worst = worstAt(middle);
    if (middle_worst <= 0.0) {
      passing = middle;
      passing_worst = middle_worst;
    } else {
      failing = middle;
    }
  }
  result.level = passing;
  result.worst_residual = passing_worst;
  return result;
}

}  // namespace dnmpc
