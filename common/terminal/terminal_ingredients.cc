#include "common/terminal/terminal_ingredients.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "common/settings/setting_names.h"
#include "common/terminal/discrete_lqr.h"
#include "common/terminal/lmi_terminal_design.h"
#include "common/terminal/nonlinear_terminal_check.h"
#include "common/terminal/terminal_set.h"

namespace dnmpc {
namespace {

void requireSymmetricPsd(const StateMatrix& matrix, const char* name) {
  const double scale = 1.0 + matrix.norm();
  if ((matrix - matrix.transpose()).norm() > 1e-12 * scale ||
      Eigen::SelfAdjointEigenSolver<StateMatrix>(matrix).eigenvalues().minCoeff() <
          -1e-12 * scale) {
    throw std::invalid_argument(std::string("terminal design: ") + name +
                                " must be symmetric positive semidefinite");
  }
}

}  // namespace

TerminalIngredients designTerminalIngredients(const VehicleModel& model, double cruise_speed_mps,
                                              const StateMatrix& Q, const InputWeight& R,
                                              const StateMatrix& S_sum, double max_thrust_n,
                                              double max_yaw_rate_radps, TerminalMethod method,
                                              const TerminalDesignSettings& settings) {
  if (!(settings.lyapunov_margin > 0.0) || !std::isfinite(settings.lyapunov_margin)) {
    throw std::invalid_argument("terminal design: lyapunov_margin must be > 0, got " +
                                std::to_string(settings.lyapunov_margin));
  }
  requireSymmetricPsd(Q, "the state weight Q");
  requireSymmetricPsd(S_sum, "the neighbour weight sum S_sum");
  const StateMatrix M = Q + S_sum;
  if (!(Eigen::SelfAdjointEigenSolver<StateMatrix>(M).eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument("terminal design: Q + S_sum must be positive definite");
  }
  const CruiseLinearization linearization = linearizeAtCruise(model, cruise_speed_mps);
  const DiscreteLqrSolution lqr = solveDiscreteLqr(linearization.A, linearization.B, M, R);

  TerminalIngredients ingredients;
  ingredients.method = method;
  ingredients.cruise_input = linearization.cruise_input;
  ingredients.cruise_speed_mps = cruise_speed_mps;
  switch (method) {
    case TerminalMethod::kLqr:
      ingredients.gain = lqr.gain;
      ingredients.terminal_weight = (1.0 + settings.lyapunov_margin) * lqr.cost_to_go;
      break;
    case TerminalMethod::kLmi: {
      const LmiTerminalDesign design =
          designLmiTerminal(linearization, M, R, lqr, max_thrust_n, max_yaw_rate_radps,
                            settings.lyapunov_margin, settings.terminal_cost_cap);
      ingredients.gain = design.gain;
      ingredients.terminal_weight = design.terminal_weight;
      break;
    }
    default:
      throw std::invalid_argument("weights.terminal_method: not a method (" +
                                  std::to_string(static_cast<int>(method)) + ")");
  }
  ingredients.linear_level =
      terminalLevel(ingredients.gain, ingredients.terminal_weight, ingredients.cruise_input,
                    max_thrust_n, max_yaw_rate_radps);
  ingredients.level =
      nonlinearTerminalLevel(model, linearization, ingredients.gain, ingredients.terminal_weight, M,
                             R, ingredients.linear_level, settings.nonlinear_check_directions,
                             settings.nonlinear_check_shells)
          .level;
  ingredients.log_volume = ellipsoidLogVolume(ingredients.terminal_weight, ingredients.level);
  ingredients.linear_log_volume =
      ellipsoidLogVolume(ingredients.terminal_weight, ingredients.linear_level);
  ingredients.volume = std::exp(ingredients.log_volume);
  ingredients.closed_loop = linearization.A + linearization.B * ingredients.gain;
  const StateMatrix residual = terminalLyapunovResidual(
      linearization.A, linearization.B, ingredients.gain, ingredients.terminal_weight, Q, R, S_sum);
  ingredients.lyapunov_max_eigenvalue =
      Eigen::SelfAdjointEigenSolver<StateMatrix>(residual).eigenvalues().maxCoeff();
  if (!(ingredients.lyapunov_max_eigenvalue <= 0.0)) {
    throw std::runtime_error("terminal design (" + settingName(method) +
                             "): the Lyapunov residual has a positive eigenvalue " +
                             std::to_string(ingredients.lyapunov_max_eigenvalue));
  }
  return ingredients;
}

}  // namespace dnmpc
