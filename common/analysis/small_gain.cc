#include "common/analysis/small_gain.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/settings/scenario_graph.h"
#include "common/terminal/agent_terminal.h"

namespace dnmpc {
namespace {

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

double largestEigenvalue(const StateMatrix& matrix) {
  return Eigen::SelfAdjointEigenSolver<StateMatrix>(matrix, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

double smallestEigenvalue(const StateMatrix& matrix) {
  return Eigen::SelfAdjointEigenSolver<StateMatrix>(matrix, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

// The ranges both gains need.
void requireGainRanges(int prediction_steps, double neighbour_bound_w_max, double lambda_s_max,
                       double lambda_q_min_neighbour, int neighbourhood_size) {
  require(prediction_steps >= 1,
          "small gain: prediction_steps must be >= 1, got " + std::to_string(prediction_steps));
  require(std::isfinite(neighbour_bound_w_max) && neighbour_bound_w_max >= 0.0,
          "small gain: the neighbour bound w_max must be finite and >= 0, got " +
              std::to_string(neighbour_bound_w_max));
  require(std::isfinite(lambda_s_max) && lambda_s_max >= 0.0,
          "small gain: lambda_S,max must be finite and >= 0, got " + std::to_string(lambda_s_max));
  require(std::isfinite(lambda_q_min_neighbour) && lambda_q_min_neighbour > 0.0,
          "small gain: lambda_Q,min of the neighbour must be finite and > 0, got " +
              std::to_string(lambda_q_min_neighbour));
  require(neighbourhood_size >= 1, "small gain: the neighbourhood size M must be >= 1, got " +
                                       std::to_string(neighbourhood_size));
}

}  // namespace

double SmallGainFunction::operator()(double r) const {
  const double clamped = std::max(0.0, r);
  return sqrt_coefficient * std::sqrt(clamped) + linear_coefficient * clamped;
}

SmallGainFunction remarkOneGain(int prediction_steps, double neighbour_bound_w_max,
                                double lambda_s_max, double lambda_q_min_neighbour,
                                int neighbourhood_size, double k) {
  requireGainRanges(prediction_steps, neighbour_bound_w_max, lambda_s_max, lambda_q_min_neighbour,
                    neighbourhood_size);
  require(std::isfinite(k) && k > 0.0,
          "small gain: k must be finite and > 0, got " + std::to_string(k));
  SmallGainFunction gain;
  gain.sqrt_coefficient = static_cast<double>(prediction_steps - 1) * neighbour_bound_w_max *
                          lambda_s_max / ((k + 1.0) * std::sqrt(lambda_q_min_neighbour));
  gain.linear_coefficient = static_cast<double>(neighbourhood_size - 1) * lambda_s_max /
                            ((k + 1.0) * lambda_q_min_neighbour);
  return gain;
}

const char* toString(SmallGainGains gains) {
  return gains == SmallGainGains::kCorrected ? "corrected" : "remark_1";
}

SmallGainFunction correctedGain(int prediction_steps, double neighbour_bound_w_max,
                                double lambda_s_max, double lambda_q_min_own,
                                double lambda_qf_max_own, double lambda_q_min_neighbour,
                                int neighbourhood_size, double k) {
  require(std::isfinite(k) && k >= 0.0,
          "small gain: the decrease margin k must be finite and >= 0, got " + std::to_string(k));
  require(std::isfinite(lambda_q_min_own) && lambda_q_min_own > 0.0,
          "small gain: lambda_Q,min of the agent must be finite and > 0, got " +
              std::to_string(lambda_q_min_own));
  require(std::isfinite(lambda_qf_max_own) && lambda_qf_max_own > 0.0,
          "small gain: lambda_Qf,max of the agent must be finite and > 0, got " +
              std::to_string(lambda_qf_max_own));
  requireGainRanges(prediction_steps, neighbour_bound_w_max, lambda_s_max, lambda_q_min_neighbour,
                    neighbourhood_size);
  const double rho = lambda_qf_max_own / lambda_q_min_own;
  SmallGainFunction gain;
  // sigma_2's Lipschitz constant of the interaction cost in w is 2 lambda_S w_max
  // (docs/design/theory.md, step 2), counted for w_t and w_{t+1}: the factor 4.
  gain.sqrt_coefficient = 4.0 * (1.0 + k) * rho * static_cast<double>(prediction_steps - 1) *
                          neighbour_bound_w_max * lambda_s_max / std::sqrt(lambda_q_min_neighbour);
  gain.linear_coefficient = 2.0 * ((1.0 + k) * rho + static_cast<double>(prediction_steps)) *
                            static_cast<double>(neighbourhood_size - 1) * lambda_s_max /
                            lambda_q_min_neighbour;
  return gain;
}

SmallGainNetwork makeSmallGainNetwork(const Topology& topology,
                                      const std::vector<SmallGainAgentParameters>& parameters,
                                      int prediction_steps, double k, SmallGainGains gains) {
  require(static_cast<int>(parameters.size()) == topology.size(),
          "small gain: expected parameters for " + std::to_string(topology.size()) +
              " agents, got " + std::to_string(parameters.size()));
  SmallGainNetwork network;
  network.gains = gains;
  network.k = k;
  network.prediction_steps = prediction_steps;
  network.blocks = topology.stronglyConnectedBlocks();
  network.strongly_connected = topology.isStronglyConnected();
  std::vector<int> block_of(static_cast<std::size_t>(topology.size()), 0);
  for (std::size_t b = 0; b < network.blocks.size(); ++b) {
    for (int id : network.blocks[b]) block_of[topology.indexOf(id)] = static_cast<int>(b);
  }
  for (int index = 0; index < topology.size(); ++index) {
    const int id = topology.ids()[index];
    SmallGainAgent agent;
    agent.id = id;
    agent.block = block_of[index];
    agent.parameters = parameters[index];
    const std::vector<int>& in = topology.inNeighbours(id);
    agent.neighbourhood_size = 1 + static_cast<int>(in.size());
    for (int neighbour_id : in) {
      SmallGainEdge edge;
      edge.neighbour_id = neighbour_id;
      edge.neighbour_index = topology.indexOf(neighbour_id);
      edge.same_block = block_of[edge.neighbour_index] == agent.block;
      const SmallGainAgentParameters& p = agent.parameters;
      const double lambda_q_neighbour = parameters[edge.neighbour_index].lambda_q_min;
      edge.gain =
          gains == SmallGainGains::kCorrected
              ? correctedGain(prediction_steps, p.neighbour_bound, p.lambda_s_max, p.lambda_q_min,
                              p.lambda_qf_max, lambda_q_neighbour, agent.neighbourhood_size, k)
              : remarkOneGain(prediction_steps, p.neighbour_bound, p.lambda_s_max,
                              lambda_q_neighbour, agent.neighbourhood_size, k);
      agent.edges.push_back(edge);
    }
    double max_sqrt = 0.0, max_linear = 0.0;
    for (const SmallGainEdge& edge : agent.edges) {
      max_sqrt = std::max(max_sqrt, edge.gain.sqrt_coefficient);
      max_linear = std::max(max_linear, edge.gain.linear_coefficient);
    }
    agent.offset = max_linear < 1.0 ? std::pow(max_sqrt / (1.0 - max_linear), 2)
                                    : std::numeric_limits<double>::infinity();
    network.agents.push_back(std::move(agent));
  }
  return network;
}

SmallGainNetwork designSmallGainNetwork(const ScenarioSettings& scenario,
                                        const std::map<int, double>& neighbour_bounds, double k,
                                        SmallGainGains gains) {
  const Topology topology = scenarioTopology(scenario);
  const StateMatrix q = scenario.weights.state_weight_diag.asDiagonal();
  const double lambda_q_min = smallestEigenvalue(q);
  std::vector<SmallGainAgentParameters> parameters;
  for (const AgentSettings& agent : scenario.agents) {
    SmallGainAgentParameters p;
    p.lambda_q_min = lambda_q_min;
    for (int j : agent.in_neighbours) {
      p.lambda_s_max =
          std::max(p.lambda_s_max,
                   largestEigenvalue(interactionWeight(scenario, agent, agentById(scenario, j))));
    }
    const auto bound = neighbour_bounds.find(agent.id);
    require(bound != neighbour_bounds.end(),
            "small gain: no neighbour bound w_max for agent " + std::to_string(agent.id));
    p.neighbour_bound = bound->second;
    if (gains == SmallGainGains::kCorrected) {
      p.lambda_qf_max = largestEigenvalue(designAgentTerminal(scenario, agent).terminal_weight);
    }
    parameters.push_back(p);
  }
  return makeSmallGainNetwork(topology, parameters, scenario.horizon.prediction_steps, k, gains);
}

void checkSmallGain(const SmallGainNetwork& network,
                    const Eigen::Ref<const Eigen::VectorXd>& values, SmallGainStepCheck* out) {
  const std::size_t agent_count = network.agents.size();
  out->agents.resize(agent_count);
  out->block_satisfied.assign(network.blocks.size(), true);
  for (std::size_t i = 0; i < agent_count; ++i) {
    const SmallGainAgent& agent = network.agents[i];
    SmallGainAgentCheck& check = out->agents[i];
    check = SmallGainAgentCheck{};
    const double value = values(static_cast<Eigen::Index>(i));
    if (std::isnan(value)) continue;
    check.has_value = true;
    check.value = value;
    for (const SmallGainEdge& edge : agent.edges) {
      const double neighbour_value = values(edge.neighbour_index);
      if (std::isnan(neighbour_value)) continue;
      const double gain = edge.gain(neighbour_value);
      if (check.max_gain_neighbour < 0 || gain > check.max_gain) {
        check.max_gain = gain;
        check.max_gain_neighbour = edge.neighbour_id;
      }
      if (edge.same_block && (check.max_block_neighbour < 0 || gain > check.max_block_gain)) {
        check.max_block_gain = gain;
        check.max_block_neighbour = edge.neighbour_id;
      }
    }
    // The max over an empty set is 0: an agent hearing nobody needs V_i > 0.
    check.satisfied = value > check.max_gain;
    check.block_satisfied = value > check.max_block_gain;
    check.above_offset = value > agent.offset;
    if (!check.block_satisfied) out->block_satisfied[agent.block] = false;
  }
  out->network_satisfied = std::all_of(out->block_satisfied.begin(), out->block_satisfied.end(),
                                       [](bool satisfied) { return satisfied; });
}

}  // namespace dnmpc
