// One agent's NMPC (the paper's Problem 1) as a sparse nonlinear program.
//
// Multiple shooting over N_p steps; inputs u_0..u_{N_c-1} are free, later inputs follow the
// auxiliary law u_k = u_ref,k + K T(psi_k) (x_k - g_k) (K designed about cruise, applied in
// the goal's frame T(psi_k), the dynamics being rotation equivariant). Cost (eq. cost1/colav_cost):
//   J = sum_{k<N_p} |x_k - g_k|^2_{Q_k} + |u_k - u_ref,k|^2_R + sum_j |x_k - w_jk + a_ijk|^2_{S_ij,k}
//       + |x_N - g_N|^2_{Q_f,N},   minimised as (J + J_0)(1 + Phi),  Phi = sum_j c_j / D_j
// with every weight in the goal's frame, Q_k = T(psi_k)' Q T(psi_k) (the paper's Q at heading 0),
// so the whole problem is equivariant under rotations of the plane.
// (J_0 = potential_cost_floor, 0 in the paper's eq. colav_cost).
// To keep the Hessian sparse, J and each D_j = sum_k lambda_jk d_jk are lifted into auxiliary
// variables with equality constraints: the product then couples only (s_J, D_1..D_m), and
// every other second derivative stays inside one stage. With no neighbour on collision course
// nothing is lifted (J is the objective): the lifted row is dense and costs the linear solver. The terminal set, the yaw-rate bound
// after N_c and the tail's input bounds are softened by one slack sigma >= 0 with an exact
// penalty, so the problem is always feasible; sigma > 0 is reported. Input bounds on the free
// inputs and the yaw-rate bound up to N_c are hard, so applied inputs never violate them.
// In constraint mode (SeparationConstraint) each nearby agent adds N_p linear rows and one
// slacks with an exact penalty: no Hessian entry, and the potential is off (or, in the distance
// form, N_p nonconvex distance rows with their Hessian on the stage's position block).
#pragma once

#include <vector>

#include "common/core/types.h"
#include "common/core/vehicle_model.h"
#include "common/core/model_derivatives.h"
#include "common/nmpc/nlp_layout.h"
#include "common/nmpc/nonlinear_program.h"
#include "common/potential/collision_potential.h"

namespace dnmpc {

// Constant per agent.
struct LocalProblemConfig {
  int prediction_steps = 50;              // N_p
  int control_steps = 15;                 // N_c
  StateMatrix state_weight = StateMatrix::Identity();      // Q
  InputWeight input_weight = InputWeight::Identity();      // R
  GainMatrix terminal_gain = GainMatrix::Zero();           // K (about cruise, goal frame)
  StateMatrix terminal_weight = StateMatrix::Identity();   // Q_f (goal frame)
  // Q and S_ij weigh the error in the reference's frame T(psi_k) (along-track, cross-track),
  // as K and Q_f already do, so the controller is the same at every heading; false weighs world
  // x and y (the paper as printed: identical at heading 0, not under rotation).
  bool reference_frame_cost = true;
  double terminal_level = 1.0;            // a: X_f = {e : e' Q_f e <= a}
  double max_thrust_n = 6.0;
  double max_yaw_rate_radps = 1.0;
  double soft_constraint_penalty = 1e3;   // rho of the exact penalty on sigma
  // Soft input and yaw-rate bounds on the auxiliary-law tail (k >= N_c); without them only
  // the terminal set constrains the tail (inside X_f the law respects the bounds).
  bool soft_tail_constraints = true;
  // J_0 in (J + J_0)(1 + Phi). With J_0 = 0 (the paper) an agent exactly on its reference
  // (J = 0) feels no repulsion at all; a constant leaves the optimum unchanged when no
  // neighbour is on collision course.
  double potential_cost_floor = 0.0;
  double distance_smoothing_m = kDefaultDistanceSmoothingM;  // d = sqrt(|p - q|^2 + eps^2)
};

// Interaction with one in-neighbour: the term |x_k - target_k|^2_weight with
// target_k = w_jk - a_ijk (the neighbour's decoded plan minus the alignment vector).
struct NeighbourTerm {
  StateSamples target;        // kStateSize x (N_p + 1), at the agent's own sample times
  StateMatrix weight = StateMatrix::Zero();  // S_ij
};

// Separation from one nearby agent as half-planes (collision.mode = constraints): for
// k = 1..N_p, normal_k . p_k + s >= lower_k, with p_k the own planned position, normal_k a unit
// vector from the neighbour's predicted position q_k towards the agent, lower_k =
// normal_k . q_k + R_min + margin_k, and s_k >= 0 one slack per row with the exact penalty
// separation_penalty * s_k (one slack per neighbour would let a row that cannot hold, e.g.
// at k = 1 when the vehicle is already inside the margin, relax every other row too). Any unit normal works: the half-plane {p : n . (p - q) >= r} lies
// outside the disc of radius r about q, so a plan with s = 0 keeps the true distance. The
// controller re-linearises (chooses the normals) at every step's warm start.
//
// distance_form (collision.constraint_form = distance): the exact, nonconvex row
// d(p_k, centre_k) + s_k >= lower_k instead, with d = sqrt(|p - q|^2 + eps^2) the smoothed
// distance (eps = distance_smoothing_m) and lower_k = sqrt((R_min + margin_k)^2 + eps^2), so a
// row with s = 0 holds exactly when |p_k - q_k| >= R_min + margin_k. Its Hessian is
// lambda_k (I - u u') / d on the (x_k, y_k) block of the stage; normals are unused.
struct SeparationConstraint {
  int neighbour_id = 0;
  Eigen::Matrix<double, 2, Eigen::Dynamic> normals;  // 2 x (N_p + 1), unit; column 0 unused
  Eigen::VectorXd lower_m;                           // N_p + 1; entry 0 unused
  bool distance_form = false;
  Eigen::Matrix<double, 2, Eigen::Dynamic> centres;  // distance_form: q_k, 2 x (N_p + 1)
};

// Everything one solve needs besides the decision variables.
struct LocalProblemData {
  State initial_state = State::Zero();  // x_0
  // Offset-free MPC: the disturbance estimate added to every predicted step,
  // x_{k+1} = F(x_k, u_k) + model_offset (a constant: no derivative changes). Zero: the model.
  State model_offset = State::Zero();
  StateSamples goal;                    // g_k, k = 0..N_p (heading continuous)
  InputSamples reference_input;         // u_ref,k, k = 0..N_p - 1
  std::vector<NeighbourTerm> neighbours;
  // Neighbours on collision course only (scheduled with scheduleNeighbourTerm): c_j / D_j.
  std::vector<NeighbourPotentialTerm> collisions;
  // Nearby agents under separation constraints (constraint mode), with their penalty.
  std::vector<SeparationConstraint> separations;
  double separation_penalty = 1e4;      // per metre of slack and row, at the last row
  // The penalty falls linearly from ratio x separation_penalty at k = 1 to separation_penalty
  // at k = N_p: a violation soon costs more than one far ahead, which later steps re-plan.
  double separation_penalty_ratio = 1.0;
};

// Decision variables as trajectories.
struct LocalPlan {
  StateSamples states;   // x_0..x_N
  InputSamples inputs;   // u_0..u_{N-1} (tail from the auxiliary law)
  double slack = 0.0;    // sigma
  // Largest separation slack [m] over the constrained neighbours: how far inside R_min +
  // margin the plan had to go (0 when every separation constraint holds).
  double separation_slack_m = 0.0;
};

// Rotation of (x, y) and (vx, vy) into a frame of the given heading; theta and omega unchanged.
StateMatrix headingFrame(double heading_rad);

class LocalProblem final : public NonlinearProgram {
 public:
  LocalProblem(const VehicleModel& model, const LocalProblemConfig& config);

  // Sets the data of the next solve and its starting point; reshapes the program when the
  // number of collision terms changes (allocation only then).
  void setData(const LocalProblemData& data, const LocalPlan& warm_start);
  const LocalProblemData& data() const { return data_; }
  const LocalProblemConfig& config() const { return config_; }

  // Cost pieces of a plan, evaluated directly (not through the lifted variables).
  double cost(const LocalPlan& plan) const;       // J
  double potential(const LocalPlan& plan) const;  // Phi with the current collision terms
  // Auxiliary law at stage k (k >= N_c uses it inside the program).
  Input auxiliaryInput(int k, const State& x) const;

  // Packs and unpacks decision vectors. fromVector fills tail inputs from the law.
  void toVector(const LocalPlan& plan, Eigen::Ref<Eigen::VectorXd> z) const;
  void fromVector(const Eigen::Ref<const Eigen::VectorXd>& z, LocalPlan* plan) const;

  // NonlinearProgram
  NlpDimensions dimensions() const override { return layout_.dimensions; }
  void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd> variable_upper,
              Eigen::Ref<Eigen::VectorXd> constraint_lower,
              Eigen::Ref<Eigen::VectorXd> constraint_upper) const override;
  void startingPoint(Eigen::Ref<Eigen::VectorXd> z) const override { z = start_; }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& z) override;
  void objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                         Eigen::Ref<Eigen::VectorXd> gradient) override;
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> g) override;
  void jacobianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                         Eigen::Ref<Eigen::VectorXi> columns) const override;
  void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                      Eigen::Ref<Eigen::VectorXd> values) override;
  void hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                        Eigen::Ref<Eigen::VectorXi> columns) const override;
  void hessianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                     Eigen::Ref<Eigen::VectorXd> values) override;

  // Layout (nlp_layout.h), public for tests and diagnostics.
  const NlpLayout& layout() const { return layout_; }
  int stateOffset(int k) const { return layout_.stateOffset(k); }  // k = 1..N_p
  int inputOffset(int k) const { return layout_.inputOffset(k); }  // k = 0..N_c - 1
  int slackIndex() const { return layout_.slack_index; }
  bool lifted() const { return layout_.lifted; }
  int costIndex() const { return layout_.cost_index; }  // valid when lifted()
  int distanceIndex(int j) const { return layout_.distanceIndex(j); }
  int separationSlackIndex(int j, int k) const {  // k = 1..N_p
    return layout_.separationSlackIndex(j, k);
  }
  int separationRow(int j, int k) const { return layout_.separationRow(j, k); }
  double separationPenalty(int k) const;  // k = 1..N_p

 private:
  using StageMatrix = StateInputHessian;  // (x_k, u_k)

  void reshape(int collision_count, int separation_count);
  State stateAt(const Eigen::Ref<const Eigen::VectorXd>& z, int k) const;
  Input inputAt(const Eigen::Ref<const Eigen::VectorXd>& z, int k) const;  // law for k >= N_c
  double costOf(const Eigen::Ref<const Eigen::VectorXd>& z) const;  // J
  // Stage k < N_p of J: |x - g_k|^2_{Q_k} + |u - u_ref,k|^2_R + sum_j |x - target_jk|^2_{S_ij,k}.
  double stageCost(int k, const State& x, const Input& u) const;
  const StateMatrix& neighbourWeight(int j, int k) const {
    return neighbour_weight_[static_cast<std::size_t>(j) * layout_.horizon + k];
  }
  // The left side of separation row k without its slack: n_k . p, or the smoothed distance
  // from the centre in the distance form.
  double separationValue(const SeparationConstraint& c, int k, const Vector2& position) const;
  // Gradient of J wrt x_k (k = 1..N_p) and u_k (k < N_c).
  State costStateGradient(const Eigen::Ref<const Eigen::VectorXd>& z, int k) const;

  VehicleModel model_;
  LocalProblemConfig config_;
  LocalProblemData data_;
  Eigen::VectorXd start_;

  // Per-stage constants, rebuilt by setData.
  std::vector<GainMatrix, Eigen::aligned_allocator<GainMatrix>> tail_gain_;       // L_k = K T_k
  StateMatrix terminal_weight_world_ = StateMatrix::Identity();                    // T_N' Q_f T_N
  using StateMatrices = std::vector<StateMatrix, Eigen::aligned_allocator<StateMatrix>>;
  StateMatrices stage_state_weight_;   // Q_k = T_k' Q T_k, k < N_p
  StateMatrices neighbour_weight_;     // S_ij,k = T_k' S_ij T_k, index j * N_p + k
  StateMatrices stage_state_hessian_;  // 2 (Q_k + sum_j S_ij,k)

  NlpLayout layout_;
  Eigen::MatrixXd lifted_block_;     // scratch: the (s_J, D) Hessian block
  mutable PlanarSamples positions_;  // scratch: own planned positions
};

}  // namespace dnmpc
