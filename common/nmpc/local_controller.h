// One agent's receding-horizon controller (Algorithm 1, lines 5-7): builds Problem 1 from the
// goal and the neighbours' delay-corrected plans, gain-schedules the collision potential from
// the warm start, solves, and falls back safely when the solver does not deliver.
#pragma once

#include <memory>
#include <vector>

#include "common/core/types.h"
#include "common/core/vehicle_model.h"
#include "common/nmpc/local_problem.h"
#include "common/nmpc/nonlinear_program.h"
#include "common/potential/spatial_filter_design.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

struct LocalControllerConfig {
  LocalProblemConfig problem;            // horizons, weights, terminal ingredients, bounds
  CollisionSettings collision;           // potential on/off, R_min, filter kind
  SpatialFilterBoundTerms filter_bound;  // constant parts of a_bar_t (Theorem T:Collav)
  double lipschitz_region_norm = 10.0;   // |z_o| of section V's Lipschitz constants
  double disturbance_gain = 0.0;         // estimation.disturbance_gain (0: off)
};

// What the agent knows of one neighbour at solve time, sampled at its own times t + kT.
struct NeighbourInput {
  int id = 0;
  StateSamples plan;                                     // decoded, delay-corrected, 6 x (N_p + 1)
  Eigen::Matrix<double, 2, Eigen::Dynamic> alignment_m;  // a_ij,k in the world frame (2 x (N_p+1))
  StateMatrix weight = StateMatrix::Zero();              // S_ij; zero: collision avoidance only
  // Constraint mode: the separation margin on top of R_min at each sample (N_p + 1): codec
  // error bound and plan age for a decoded plan, growing prediction margin for an agent only
  // sensed (its plan then is a constant-velocity prediction). Empty: zero margin.
  Eigen::VectorXd margin_m;
  // For the logs (neighbour_plans.csv), not the solve: column 0 time of the decoded plan this
  // input came from; NaN for an agent only sensed.
  double plan_stamp_s = 0.0;
};

// Why the solver's plan was not used (a cause); ControlStep::fallback_plan says what was used
// instead.
enum class FallbackReason : int {
  kNone = 0,
  kNotConverged = 1,  // the solve ended neither optimal nor acceptable (after any retry)
  kNonFinite = 2,     // the solution contained NaN or Inf
};
const char* toString(FallbackReason reason);  // "none", "not_converged", "non_finite"

// The plan applied when the solver's was not.
enum class FallbackPlan : int {
  kNone = 0,
  kShiftedPreviousPlan = 1,  // the previous step's plan, shifted by the steps that passed
  kAuxiliaryLaw = 2,         // no previous plan: the terminal (auxiliary) law, saturated
};
const char* toString(FallbackPlan plan);  // "none", "shifted_previous_plan", "auxiliary_law"

struct ControlStep {
  Input applied_input = Input::Zero();  // within the bounds, always finite
  LocalPlan plan;                       // x_0..x_N and u_0..u_{N-1} from now
  SolveResult solve;                    // of the last solve of this step
  int solves = 0;                       // 1, or 2 after a re-solve with the potential switched on
  FallbackReason fallback = FallbackReason::kNone;
  FallbackPlan fallback_plan = FallbackPlan::kNone;
  double cost = 0.0;                  // J of the plan (the paper's V)
  double potential = 0.0;             // Phi of the plan
  int collision_terms = 0;            // neighbours on collision course (potential) or under
                                      // separation constraints (constraints mode)
  SpatialFilterDesign filter_design;  // a_bar_t and the ratio used this step
  State disturbance = State::Zero();  // the offset added to each predicted step (0: off)
};

class LocalController {
 public:
  LocalController(const VehicleModel& model, const LocalControllerConfig& config,
                  std::unique_ptr<NlpSolver> solver);

  // One step at time t from the measured state; goal is g_k at t + kT (6 x (N_p + 1)).
  // steps_since_previous (>= 1): sample periods since the previous call, more than one when a
  // real-time agent skipped late steps, during which the vehicle held the last input: the
  // warm start is the previous plan shifted that far (at most a horizon), and the disturbance
  // estimate compares with the model run that long under the held input (not updated after a
  // gap longer than the horizon).
  ControlStep step(const State& state, const StateSamples& goal,
                   const std::vector<NeighbourInput>& neighbours, int steps_since_previous = 1);

  const LocalControllerConfig& config() const { return config_; }
  const VehicleModel& model() const { return model_; }

 private:
  void buildData(const State& state, const StateSamples& goal,
                 const std::vector<NeighbourInput>& neighbours);
  // Rolls the model out from the state under the reference input, plus (feedback) the
  // auxiliary law, saturated: the first guess (open loop) and the last-resort fallback (law).
  void rollOut(const State& state, bool feedback, LocalPlan* plan) const;
  // The previous plan moved on by `steps` sample periods (clamped to 1..N_p), starting at
  // `state`; the tail it opens is the auxiliary law rolled on from the previous plan's end.
  void shiftPlan(const LocalPlan& previous, const State& state, int steps,
                 LocalPlan* shifted) const;
  // Schedules neighbours' collision terms from the positions of `reference`; returns count.
  int scheduleCollisions(const LocalPlan& reference, const std::vector<NeighbourInput>& neighbours,
                         const std::vector<bool>& force_on);
  // Constraint mode: half-planes for the neighbours that the reference comes near (or that
  // force_on names), linearised at the reference's positions; returns the count.
  int scheduleSeparations(const LocalPlan& reference, const std::vector<NeighbourInput>& neighbours,
                          const std::vector<bool>& force_on);
  double marginAt(const NeighbourInput& neighbour, int k) const;
  // Closest approach to a neighbour of a plan, minus R_min + margin: < 0 is a violation.
  double clearance(const LocalPlan& plan, const NeighbourInput& neighbour) const;
  Input saturate(const Input& u) const;
  // Limits the differential thrust so that the next yaw rate stays within its bound.
  Input governYawRate(const Input& u, double yaw_rate_radps) const;

  VehicleModel model_;
  LocalControllerConfig config_;
  std::unique_ptr<NlpSolver> solver_;
  LocalProblem problem_;
  LocalProblemData data_;
  LocalPlan previous_plan_;
  bool has_previous_plan_ = false;
  // Offset-free MPC (config_.disturbance_gain > 0): the last measured state and applied input,
  // and the smoothed one-step prediction error.
  State last_state_ = State::Zero();
  Input last_input_ = Input::Zero();
  bool has_last_ = false;
  State disturbance_ = State::Zero();
  FilterParameters filter_;
  bool constraint_mode_ = false;  // collision.mode constraints (and enabled)
  bool distance_form_ = false;    // collision.constraint_form distance
  std::vector<bool> separated_;   // per neighbour: under separation constraints this solve
  Eigen::VectorXd solution_;
  double yaw_decay_ = 1.0;  // omega+ = yaw_decay_ omega + yaw_gain_ (u_R - u_L)
  double yaw_gain_ = 0.0;
  // Scratch, sized once.
  PlanarSamples own_positions_;
  PlanarSamples neighbour_positions_;
  std::vector<NeighbourPotentialTerm> scheduled_;
};

}  // namespace dnmpc
