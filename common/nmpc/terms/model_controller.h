// One agent's NMPC for any registered vehicle model, built from the term list: dynamics, the
// tracking cost (stages 1..N-1), the input cost, the terminal cost (stage N), the model's boxes
// and path constraints, the separation half-spaces in constraint mode, and the world's
// (obstacles and the operating area, common/world/obstacles.h). Each step re-plans
// from the measured state, warm-started with the previous plan shifted by one step.
// (The hovercraft's paper controller with its terminal set, auxiliary law and potential is
// LocalController, local_controller.h.)
#pragma once

#include <memory>
#include <vector>

#include "common/nmpc/nonlinear_program.h"
#include "common/nmpc/terms/bounds_terms.h"
#include "common/nmpc/terms/dynamics_term.h"
#include "common/nmpc/terms/potential_term.h"
#include "common/nmpc/terms/separation_term.h"
#include "common/potential/filter_weights.h"
#include "common/nmpc/terms/term_program.h"
#include "common/nmpc/terms/tracking_terms.h"
#include "common/vehicle/vehicle.h"
#include "common/world/obstacles.h"

namespace dnmpc {

struct ModelControllerConfig {
  int horizon_steps = 20;            // N
  // Diagonal weights in the model's component order; empty: 1 on the position, 0.1 on every
  // other state (Q), 0.1 on every input (R), 10 Q (Q_f).
  Eigen::VectorXd state_weight;
  Eigen::VectorXd input_weight;
  Eigen::VectorXd terminal_weight;
  // Constraint mode: a neighbour whose prediction comes within this distance [m] of the own
  // warm start gets half-spaces keeping the plan separation_radius_m away (0: off).
  double separation_radius_m = 0.0;
  double separation_horizon_m = 10.0;   // neighbours farther than this at every step are left out
  double separation_penalty = 1e4;      // rho per metre of slack and row (at k = N)
  double separation_penalty_ratio = 4.0;
  // Pass on the right (as the hovercraft's collision.passing_offset_m): each half-space's
  // normal is taken from the relative position shifted this far [m] to the right of the
  // relative velocity (in the horizontal plane), so vehicles that meet head on, or a whole
  // symmetric crowd, all give way to their right instead of stopping face to face. The bound
  // still uses the neighbour's true position, so every half-space keeps the disc out.
  double passing_offset_m = 0.4;
  // The paper's collision potential (potential_term.h) with this R_min [m] (0: off): a
  // neighbour on collision course in the warm start (a sample inside R_min) gets the term
  // c_j / D_j with weights from `filter`; the costs are then minimised as (J + J_0)(1 + Phi).
  double potential_safety_radius_m = 0.0;
  FilterParameters filter;
  double potential_cost_floor = 1e5;      // J_0 (the paper scenarios' value)
  double distance_smoothing_m = 1e-3;     // eps of the smoothed distance
  // The static world: each obstacle that comes within obstacle_horizon_m of the warm start
  // gets one half-space per step, taken at the warm start's position of that step
  // (obstacleHalfSpace), keeping the plan obstacle_margin_m outside it; a bounded area gets one
  // row per face and step keeping the plan that far inside. Slack and penalty as the
  // separation rows'. 2D models ignore the obstacles' and the area's altitude bands.
  // The rows alone do not lead an agent round an obstacle that its reference runs through:
  // in front of it, sliding round costs more over one horizon than waiting. The reference
  // must go round (crowd_flight.h's route_clearance_m, common/world/route.h).
  std::vector<Obstacle> obstacles;
  OperatingArea area;
  double obstacle_margin_m = 0.1;
  double obstacle_horizon_m = 5.0;
};

// The reference of one solve at the agent's own sample times.
struct ModelReference {
  Eigen::MatrixXd states;  // nx x (N + 1)
  Eigen::MatrixXd inputs;  // nu x N
};

struct ModelStep {
  Eigen::VectorXd input;          // the input to apply: the plan's u_0, or the fallback's
  Eigen::MatrixXd states;         // planned x_0..x_N
  Eigen::MatrixXd inputs;         // planned u_0..u_{N-1}
  SolveResult result;
  bool fallback = false;          // the solve did not converge: the shifted previous plan's
  double separation_slack_m = 0;  // the largest separation slack of the plan
  double world_slack_m = 0;       // the largest obstacle or area slack of the plan
  int world_rows = 0;             // obstacles and area faces with rows in this solve
  int collision_terms = 0;        // neighbours on collision course (potential)
};

class ModelController {
 public:
  // The vehicle and the solver must outlive the controller.
  ModelController(const Vehicle& vehicle, const ModelControllerConfig& config, NlpSolver& solver);

  // neighbours: each nearby agent's predicted positions, d x (N + 1) at the own sample times.
  ModelStep step(const Eigen::VectorXd& measured_state, const ModelReference& reference,
                 const std::vector<Eigen::MatrixXd>& neighbours);

  const ModelControllerConfig& config() const { return config_; }
  TermProgram& program() { return program_; }

 private:
  // The stage vector of the warm start: the previous plan shifted, or the reference's inputs
  // rolled out from x_0 on the first step.
  Eigen::VectorXd warmStart(const Eigen::VectorXd& x0, const ModelReference& reference) const;
  std::vector<HalfSpaces> halfSpaces(const Eigen::VectorXd& stages,
                                     const std::vector<Eigen::MatrixXd>& neighbours) const;
  std::vector<HalfSpaces> worldHalfSpaces(const Eigen::VectorXd& stages) const;
  // The neighbours on collision course in the warm start, scheduled (weights, c_j).
  std::vector<PotentialNeighbour> potentialNeighbours(
      const Eigen::VectorXd& stages, const std::vector<Eigen::MatrixXd>& neighbours) const;
  Eigen::VectorXd plannedPosition(const Eigen::VectorXd& stages, int k) const;

  const Vehicle& vehicle_;
  ModelControllerConfig config_;
  NlpSolver& solver_;
  StageLayout layout_;
  DynamicsTerm dynamics_;
  StateTrackingTerm tracking_;
  InputTrackingTerm input_cost_;
  StateTrackingTerm terminal_;
  BoxBoundsTerm boxes_;
  PathConstraintTerm path_;
  SeparationTerm separation_;
  SeparationTerm world_;
  PotentialTerm potential_;
  TermProgram program_;
  int separation_shape_ = -1;   // neighbour counts the program was built for
  int potential_shape_ = -1;
  int world_shape_ = -1;
  Eigen::VectorXd solution_;    // last z
  Eigen::VectorXd initial_state_;  // x_0 of the current step
  bool has_plan_ = false;
  Eigen::MatrixXd plan_states_, plan_inputs_;
};

}  // namespace dnmpc
