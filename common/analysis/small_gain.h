// Small-gain verification (Theorem 4 of the paper, T:SGC, eq. SGC_expanded; Lemma 2 for weakly
// connected networks) with two sets of gains: Remark 1's, as printed, and gains derived in the
// correct orientation from the same bounds (docs/design/theory.md, "Gains in the correct
// orientation"). Both have the form gamma_ij(r) = a sqrt(r) + b r.
//
// Remark 1 (agents not on collision course), with k the paper's k-bar:
//   a = (N_p - 1) w_max^i lambda_S,max^i / ((k + 1) sqrt(lambda_Q,min^j)),
//   b = (M^i - 1) lambda_S,max^i / ((k + 1) lambda_Q,min^j).
// Correct orientation (docs/design/theory.md derives it), with k >= 0 the decrease margin
// (V_i(t+1) - V_i(t) <= -(k / (1 + k)) lambda_Q,min^i |e_i|^2 + constants when V_i >= chi_ij(V_j)
// for every in-neighbour j) and rho^i = lambda_Qf,max^i / lambda_Q,min^i:
//   a = 4 (1 + k) rho^i (N_p - 1) w_max^i lambda_S,max^i / sqrt(lambda_Q,min^j),
//   b = 2 ((1 + k) rho^i + N_p) (M^i - 1) lambda_S,max^i / lambda_Q,min^j.
// The corrected gains grow with k where Remark 1's shrink as 1 / (k + 1); k = 0 gives the
// smallest of them, so a cycle that fails at k = 0 fails for every k. k = 0 itself certifies
// nothing (no decrease margin): a cycle holding there, strictly on (r*, R], holds on each
// [r* + e, R] for some small k > 0 too, which is what a certificate needs.
// Conventions the paper leaves open (docs/reproducing-the-paper.md, "The paper's claims beside what
// this project measures"):
//  - the neighbours of i are its in-neighbours, the agents whose plans it receives: gamma_ij is
//    the influence of j's trajectory on i's cost, nonzero exactly where the connectivity matrix
//    Gamma of common/graph/topology.h has gamma_ij = 1;
//  - M^i = 1 + (number of in-neighbours): the agent and its neighbourhood, so M - 1 counts the
//    neighbour terms of the interaction cost q^i (Remark 1's psi term);
//  - lambda_S,max^i is the largest eigenvalue of the interaction weights S^ij over those
//    neighbours, lambda_Q,min^j the smallest eigenvalue of the neighbour's Q, lambda_Qf,max^i
//    the largest of the agent's terminal weight Q_f (common/terminal/agent_terminal.h);
//  - w_max^i bounds the neighbours' trajectories in the cost's error coordinates; the caller
//    chooses it (run_metrics.h takes the largest neighbour error seen in the run).
// Practical stability (ISpS): near V = 0 the sqrt term dominates, so the condition cannot hold
// for small values: with V_j = V_i = V it needs sqrt(V) > a / (1 - b). The agent's offset
// c_i = (max_j a_ij / (1 - max_j b_ij))^2 marks where that begins (ours: a fixed point of the
// gains on V, not Theorem 1's c, a radius in state space); the checks also report whether V_i
// lies above it.
// Lemma 2: the gain matrix is brought to block-triangular form (Topology's strongly connected
// blocks); each diagonal block must satisfy the condition over its own in-block neighbours, the
// blocks taken in order. A block of one agent only needs V_i > 0. For a strongly connected
// network there is one block and the two checks coincide.
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>

#include "common/core/types.h"
#include "common/graph/topology.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// The paper's k-bar of Remark 1 (rho(s) = k s), used for its Fig. 3.
inline constexpr double kPaperSmallGainK = 5e3;
// The decrease margin of the corrected gains: 0, their smallest (see above).
inline constexpr double kCorrectedSmallGainK = 0.0;

enum class SmallGainGains { kRemarkOne, kCorrected };
const char* toString(SmallGainGains gains);  // "remark_1" | "corrected"

// gamma(r) = sqrt_coefficient sqrt(r) + linear_coefficient r, for r >= 0.
struct SmallGainFunction {
  double sqrt_coefficient = 0.0;    // a
  double linear_coefficient = 0.0;  // b
  double operator()(double r) const;
};

// Remark 1's gain. Throws std::invalid_argument unless prediction_steps >= 1, w_max >= 0,
// lambda_s_max >= 0, lambda_q_min_neighbour > 0, neighbourhood_size >= 1 and k > 0, each finite.
SmallGainFunction remarkOneGain(int prediction_steps, double neighbour_bound_w_max,
                                double lambda_s_max, double lambda_q_min_neighbour,
                                int neighbourhood_size, double k);

// The gain in the correct orientation (above). Throws std::invalid_argument for the same ranges
// as remarkOneGain, lambda_q_min_own and lambda_qf_max_own not finite and > 0, or k not finite
// and >= 0.
SmallGainFunction correctedGain(int prediction_steps, double neighbour_bound_w_max,
                                double lambda_s_max, double lambda_q_min_own,
                                double lambda_qf_max_own, double lambda_q_min_neighbour,
                                int neighbourhood_size, double k);

// What Remark 1 needs of one agent.
struct SmallGainAgentParameters {
  double lambda_s_max = 0.0;     // largest eigenvalue of S^ij over the agent's in-neighbours
  double lambda_q_min = 1.0;     // smallest eigenvalue of the agent's own Q (> 0)
  double neighbour_bound = 0.0;  // w_max^i
  double lambda_qf_max = 1.0;    // largest eigenvalue of the agent's Q_f (corrected gains, > 0)
};

struct SmallGainEdge {
  int neighbour_id = 0;     // j
  int neighbour_index = 0;  // j's index in the topology
  bool same_block = false;  // j is in i's strongly connected block (Lemma 2)
  SmallGainFunction gain;   // gamma_ij
};

struct SmallGainAgent {
  int id = 0;
  int block = 0;               // index into SmallGainNetwork::blocks
  int neighbourhood_size = 1;  // M^i
  SmallGainAgentParameters parameters;
  std::vector<SmallGainEdge> edges;  // one per in-neighbour, in the topology's order
  double offset = 0.0;               // c_i above; 0 without neighbours, inf when max b >= 1
};

struct SmallGainNetwork {
  SmallGainGains gains = SmallGainGains::kRemarkOne;
  double k = kPaperSmallGainK;
  int prediction_steps = 1;
  std::vector<SmallGainAgent> agents;    // in topology index order
  std::vector<std::vector<int>> blocks;  // Topology::stronglyConnectedBlocks(), as ids
  bool strongly_connected = false;
};

// The network from a topology and per-agent parameters (by topology index). Throws
// std::invalid_argument when the sizes differ or a parameter is out of range.
SmallGainNetwork makeSmallGainNetwork(const Topology& topology,
                                      const std::vector<SmallGainAgentParameters>& parameters,
                                      int prediction_steps, double k = kPaperSmallGainK,
                                      SmallGainGains gains = SmallGainGains::kRemarkOne);

// The S^ij are the agent core's: interactionWeight in common/settings/scenario_graph.h.

// The network of a scenario: weights and horizon from its settings, w_max^i from
// neighbour_bounds (by agent id; every agent must be there, else std::invalid_argument), Q_f
// from each agent's terminal design (designAgentTerminal) for the corrected gains.
SmallGainNetwork designSmallGainNetwork(const ScenarioSettings& scenario,
                                        const std::map<int, double>& neighbour_bounds,
                                        double k = kPaperSmallGainK,
                                        SmallGainGains gains = SmallGainGains::kRemarkOne);

struct SmallGainAgentCheck {
  bool has_value = false;       // V_i known at this step; the fields below need it
  double value = 0.0;           // V_i
  double max_gain = 0.0;        // max over in-neighbours with a value of gamma_ij(V_j)
  int max_gain_neighbour = -1;  // its id, -1 when no neighbour had a value
  double max_block_gain = 0.0;  // the same over in-block in-neighbours
  int max_block_neighbour = -1;
  bool satisfied = false;        // eq. SGC_expanded over all in-neighbours: V_i > max_gain
  bool block_satisfied = false;  // Lemma 2, within the block: V_i > max_block_gain
  bool above_offset = false;     // V_i > the agent's offset (the offset c_i)
};

struct SmallGainStepCheck {
  std::vector<SmallGainAgentCheck> agents;  // in network order
  std::vector<bool> block_satisfied;        // every agent with a value in the block holds
  bool network_satisfied = false;           // every block holds (Lemma 2)
};

// One step. values(k) is V of agent k (network order); NaN marks an agent without a value at
// this step: it is not checked and does not count as a neighbour. Allocates only when out's
// sizes change.
void checkSmallGain(const SmallGainNetwork& network,
                    const Eigen::Ref<const Eigen::VectorXd>& values, SmallGainStepCheck* out);

}  // namespace dnmpc
