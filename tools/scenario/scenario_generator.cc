#include "tools/scenario/scenario_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "common/core/angles.h"
#include "common/graph/formation.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc::scenario {
namespace {

// Crossing jitter, as fractions: of the angular spacing 2 pi / N, and of the radius.
constexpr double kAngleJitterFraction = 0.1;
constexpr double kRadialJitterFraction = 0.05;
// Formation: default spacing and the smallest one accepted, in units of R_min.
constexpr double kDefaultSpacingRadii = 3.0;
constexpr double kMinSpacingRadii = 1.5;
constexpr double kMaxPositionPerturbation_m = 2.0;
constexpr double kPositionPerturbationFraction = 0.4;  // of spacing - R_min
constexpr double kHeadingPerturbation_rad = 0.05;
constexpr double kWedgeArmAngle_rad = kPi / 6.0;       // 30 degrees off the backward axis

std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Uniform draws from std::mt19937_64, whose output the standard fixes; the standard
// distributions are implementation-defined, so the same seed would not give the same file
// with another library.
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double low, double high) {
    const double unit = static_cast<double>(engine_() >> 11) * 0x1.0p-53;  // [0, 1)
    return low + (high - low) * unit;
  }

 private:
  std::mt19937_64 engine_;
};

void requireAgentCount(int agents) {
  if (agents < 2 || agents > kMaxGeneratedAgents) {
    throw ScenarioGeneratorError(
        "--agents", "--agents " + std::to_string(agents) + ": expected a number of agents in [2, " +
                        std::to_string(kMaxGeneratedAgents) + "]");
  }
}

AgentSettings baseAgent(const ScenarioSettings& base) {
  AgentSettings agent;
  if (!base.agents.empty()) agent.vehicle = base.agents.front().vehicle;  // the base's vehicle
  return agent;
}

State movingState(const Vector2& position_m, double heading_rad, double speed_mps) {
  State state;
  state << position_m.x(), speed_mps * std::cos(heading_rad), position_m.y(),
      speed_mps * std::sin(heading_rad), heading_rad, 0.0;
  return state;
}

Vector2 onCircle(double radius_m, double angle_rad) {
  return radius_m * Vector2(std::cos(angle_rad), std::sin(angle_rad));
}

std::vector<int> allOthers(int agents, int id) {
  std::vector<int> others;
  for (int j = 1; j <= agents; ++j) {
    if (j != id) others.push_back(j);
  }
  return others;
}

std::vector<Vector2> shapeOffsets(FormationShape shape, int agents, double spacing_m) {
  std::vector<Vector2> offsets(static_cast<std::size_t>(agents), Vector2::Zero());
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(agents))));
  for (int a = 1; a < agents; ++a) {
    const int row = (a + 1) / 2;                  // wedge and line: pairs of followers
    const double side = a % 2 == 1 ? 1.0 : -1.0;  // left first
    switch (shape) {
      case FormationShape::kWedge:
        offsets[a] = row * spacing_m *
                     Vector2(-std::cos(kWedgeArmAngle_rad), side * std::sin(kWedgeArmAngle_rad));
        break;
      case FormationShape::kLine:
        offsets[a] = Vector2(0.0, side * row * spacing_m);
        break;
      case FormationShape::kGrid:
        // + 0.0 turns -0 into 0 (the file would read "-0").
        offsets[a] = Vector2(-spacing_m * (a / columns) + 0.0, -spacing_m * (a % columns) + 0.0);
        break;
    }
  }
  return offsets;
}

std::vector<int> followerInNeighbours(FormationTopology topology, int k,
                                      const std::vector<Vector2>& offsets, int index) {
  const int agents = static_cast<int>(offsets.size());
  switch (topology) {
    case FormationTopology::kChain:
      return {index};  // the agent ahead: id index (this one's id is index + 1)
    case FormationTopology::kKNearest: {
      std::vector<int> ahead(static_cast<std::size_t>(index));
      std::iota(ahead.begin(), ahead.end(), 0);
      std::stable_sort(ahead.begin(), ahead.end(), [&](int a, int b) {
        return (offsets[a] - offsets[index]).norm() < (offsets[b] - offsets[index]).norm();
      });
      ahead.resize(static_cast<std::size_t>(std::min(k, index)));
      std::sort(ahead.begin(), ahead.end());
      for (int& a : ahead) a += 1;  // index to id
      return ahead;
    }
    case FormationTopology::kAll:
      return allOthers(agents, index + 1);
  }
  return {};
}

// A relay chain so long that a plan can outlive the loss threshold on its way.
std::vector<std::string> relayWarnings(const ScenarioSettings& settings) {
  if (settings.delay.distribution == DelayDistribution::kNone) return {};
  const std::vector<int> hops = scenarioTopology(settings).hopsFrom(leaderId(settings));
  const auto worst = std::max_element(hops.begin(), hops.end());
  const double worst_age_s = *worst * settings.delay.max_delay_s;
  if (worst_age_s <= settings.delay.loss_threshold_s) return {};
  return {"agent " + std::to_string(settings.agents[worst - hops.begin()].id) +
          " hears the leader through " + std::to_string(*worst) + " hops: up to " +
          numberText(worst_age_s) + " s of delay (hops x delay.max_delay_s), more than delay." +
          "loss_threshold_s = " + numberText(settings.delay.loss_threshold_s) +
          " s, so some of the leader's plans will be dropped as late before they reach it"};
}

}  // namespace

namespace {

template <typename Enum>
Enum formationEnumFromName(const std::string& option, const std::string& name) {
  const std::optional<Enum> value = settingFromName<Enum>(name);
  if (!value) {
    throw ScenarioGeneratorError(
        option, option + " " + name + ": expected one of " + settingNameList<Enum>());
  }
  return *value;
}

}  // namespace

FormationShape formationShapeFromName(const std::string& name) {
  return formationEnumFromName<FormationShape>("--shape", name);
}

FormationTopology formationTopologyFromName(const std::string& name) {
  return formationEnumFromName<FormationTopology>("--topology", name);
}

GeneratedScenario randomCrossing(const ScenarioSettings& base, const RandomCrossingOptions& options) {
  const int n = options.agents;
  requireAgentCount(n);
  const double radius_m = options.radius_m;
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) {
    throw ScenarioGeneratorError("--radius-m", "--radius-m " + numberText(radius_m) +
                                                   ": expected a radius in metres > 0");
  }
  // Worst case over the jitter: two neighbours at the smallest radius, their angular gap
  // shrunk by both jitters. |p - q| >= 2 min(r_p, r_q) sin(gap / 2).
  const double spacing_rad = 2.0 * kPi / n;
  const double inner_radius_m = (1.0 - kRadialJitterFraction) * radius_m;
  const double worst_half_gap_rad = 0.5 * (1.0 - 2.0 * kAngleJitterFraction) * spacing_rad;
  const double worst_separation_m = 2.0 * inner_radius_m * std::sin(worst_half_gap_rad);
  const double safety_radius_m = base.collision.safety_radius_m;
  if (worst_separation_m < safety_radius_m) {
    const double needed_radius_m =
        safety_radius_m / (2.0 * (1.0 - kRadialJitterFraction) * std::sin(worst_half_gap_rad));
    const double ratio = safety_radius_m / (2.0 * inner_radius_m);
    const int max_agents =
        ratio < 1.0 ? static_cast<int>(std::floor((1.0 - 2.0 * kAngleJitterFraction) * kPi /
                                                  std::asin(ratio)))
                    : 1;
    throw ScenarioGeneratorError(
        "--agents",
        "--agents " + std::to_string(n) + " with --radius-m " + numberText(radius_m) +
            ": neighbouring agents could start only " + numberText(worst_separation_m) +
            " m apart (angular spacing " + numberText(spacing_rad * 180.0 / kPi) +
            " deg, jittered by +-10 % of it and +-5 % of the radius), less than the base's "
            "collision.safety_radius_m = " + numberText(safety_radius_m) +
            " m; expected at most " + std::to_string(std::max(max_agents, 1)) +
            " agents for this radius, or a radius of at least " +
            numberText(std::ceil(needed_radius_m * 10.0) / 10.0) + " m for " + std::to_string(n) +
            " agents");
  }

  ScenarioSettings settings = base;
  settings.agents.clear();
  settings.mission.waypoints_m.clear();
  const double speed_mps = base.mission.cruise_speed_mps;
  SeededUniform uniform(options.seed);
  const double rotation_rad = uniform(0.0, 2.0 * kPi);
  const double angle_jitter_rad = kAngleJitterFraction * spacing_rad;
  const double radial_jitter_m = kRadialJitterFraction * radius_m;
  double longest_path_m = 0.0;
  for (int i = 0; i < n; ++i) {
    const double start_angle_rad =
        rotation_rad + i * spacing_rad + uniform(-angle_jitter_rad, angle_jitter_rad);
    const double start_radius_m = radius_m + uniform(-radial_jitter_m, radial_jitter_m);
    const double goal_angle_rad =
        rotation_rad + i * spacing_rad + kPi + uniform(-angle_jitter_rad, angle_jitter_rad);
    const double goal_radius_m = radius_m + uniform(-radial_jitter_m, radial_jitter_m);
    const Vector2 start_m = onCircle(start_radius_m, start_angle_rad);
    const Vector2 goal_m = onCircle(goal_radius_m, goal_angle_rad);
    const Vector2 path_m = goal_m - start_m;
    longest_path_m = std::max(longest_path_m, path_m.norm());

    AgentSettings agent = baseAgent(base);
    agent.id = i + 1;
    agent.role = AgentRole::kIndependent;
    agent.initial_state = movingState(start_m, std::atan2(path_m.y(), path_m.x()), speed_mps);
    agent.in_neighbours = allOthers(n, agent.id);
    agent.waypoints_m = {start_m, goal_m};
    settings.agents.push_back(agent);
  }
  settings.duration_s = std::ceil(longest_path_m / speed_mps + options.duration_margin_s);
  settings.name = !options.name.empty()
                      ? options.name
                      : "random_crossing_n" + std::to_string(n) + "_r" + numberText(radius_m) +
                            "_s" + std::to_string(options.seed);
  settings.description =
      std::to_string(n) + " independent agents near a circle of radius " + numberText(radius_m) +
      " m (seed " + std::to_string(options.seed) + ") each fly past the centre to their " +
      "jittered antipode at " + numberText(speed_mps) + " m/s; all-to-all topology " +
      "(dnmpc-scenario random-crossing).";
  validateScenario(settings);
  if (minimumStartSeparation(settings) < safety_radius_m) {
    throw std::logic_error("randomCrossing: start separation below the bound it checked");
  }
  return {settings, {}};
}

GeneratedScenario formation(const ScenarioSettings& base, const FormationOptions& options) {
  const int n = options.agents;
  requireAgentCount(n);
  if (base.mission.waypoints_m.size() < 2) {
    throw ScenarioGeneratorError(
        "--base", "--base (scenario " + base.name + "): its mission.waypoints_m has " +
                      std::to_string(base.mission.waypoints_m.size()) +
                      " waypoints; expected a base with a leader's mission (at least two "
                      "waypoints), e.g. scenarios/paper_weak.yaml");
  }
  if (options.k < 1) {
    throw ScenarioGeneratorError("--k", "--k " + std::to_string(options.k) +
                                            ": expected at least one neighbour (>= 1)");
  }
  const double safety_radius_m = base.collision.safety_radius_m;
  const double spacing_m =
      options.spacing_m < 0.0 ? kDefaultSpacingRadii * safety_radius_m : options.spacing_m;
  if (!(std::isfinite(spacing_m) && spacing_m >= kMinSpacingRadii * safety_radius_m)) {
    throw ScenarioGeneratorError(
        "--spacing-m", "--spacing-m " + numberText(options.spacing_m) +
                           ": expected a spacing of at least 1.5 collision.safety_radius_m = " +
                           numberText(kMinSpacingRadii * safety_radius_m) + " m");
  }

  const std::vector<Vector2> offsets = shapeOffsets(options.shape, n, spacing_m);
  const Vector2 first_m = base.mission.waypoints_m[0];
  const Vector2 segment_m = base.mission.waypoints_m[1] - first_m;
  const double heading_rad = std::atan2(segment_m.y(), segment_m.x());
  const double speed_mps = base.mission.cruise_speed_mps;
  const double perturbation_m = std::min(
      kMaxPositionPerturbation_m, kPositionPerturbationFraction * (spacing_m - safety_radius_m));

  ScenarioSettings settings = base;
  settings.agents.clear();
  SeededUniform uniform(options.seed);
  for (int a = 0; a < n; ++a) {
    AgentSettings agent = baseAgent(base);
    agent.id = a + 1;
    agent.role = a == 0 ? AgentRole::kLeader : AgentRole::kFollower;
    agent.formation_offset_m = offsets[a];
    if (a > 0) {
      agent.in_neighbours = followerInNeighbours(options.topology, options.k, offsets, a);
    } else if (options.topology == FormationTopology::kAll) {
      agent.in_neighbours = allOthers(n, agent.id);
    }
    // Uniform in a disc of radius perturbation_m.
    const double radius_m = perturbation_m * std::sqrt(uniform(0.0, 1.0));
    const Vector2 displacement_m = onCircle(radius_m, uniform(0.0, 2.0 * kPi));
    const double heading_perturbation_rad =
        uniform(-kHeadingPerturbation_rad, kHeadingPerturbation_rad);
    agent.initial_state =
        movingState(first_m + headingRotation(heading_rad) * offsets[a] + displacement_m,
                    heading_rad + heading_perturbation_rad, speed_mps);
    settings.agents.push_back(agent);
  }
  const std::string shape_name = settingName(options.shape);
  const std::string topology_name = settingName(options.topology);
  settings.name = !options.name.empty() ? options.name
                                        : "formation_" + shape_name + "_" + topology_name + "_n" +
                                              std::to_string(n) + "_s" +
                                              std::to_string(options.seed);
  settings.description =
      "A leader and " + std::to_string(n - 1) + " followers in a " + shape_name + " formation, " +
      numberText(spacing_m) + " m spacing, " + topology_name + " topology" +
      (options.topology == FormationTopology::kKNearest ? " (k = " + std::to_string(options.k) + ")"
                                                        : "") +
      ", starting near the mission's first waypoint (seed " + std::to_string(options.seed) +
      "; dnmpc-scenario formation).";
  validateScenario(settings);
  if (minimumStartSeparation(settings) < safety_radius_m) {
    throw std::logic_error("formation: start separation below R_min despite the spacing bound");
  }
  return {settings, relayWarnings(settings)};
}

State transformState(const State& state, const TransformOptions& options) {
  State s = state;
  if (options.mirror) {
    s(kY) = -s(kY);
    s(kVy) = -s(kVy);
    s(kTheta) = -s(kTheta);
    s(kOmega) = -s(kOmega);
  }
  const double c = std::cos(options.rotation_rad);
  const double n = std::sin(options.rotation_rad);
  const double x = s(kX), y = s(kY), vx = s(kVx), vy = s(kVy);
  s(kX) = c * x - n * y;
  s(kY) = n * x + c * y;
  s(kVx) = c * vx - n * vy;
  s(kVy) = n * vx + c * vy;
  s(kTheta) += options.rotation_rad;
  return s;
}

GeneratedScenario transformScenario(const ScenarioSettings& base, const TransformOptions& options) {
  if (!std::isfinite(options.rotation_rad)) {
    throw ScenarioGeneratorError("--rotate-deg", "--rotate-deg: expected a finite angle");
  }
  const auto point = [&](const Vector2& p) {
    State s = State::Zero();
    s(kX) = p.x();
    s(kY) = p.y();
    s = transformState(s, options);
    return Vector2(s(kX), s(kY));
  };
  ScenarioSettings settings = base;
  for (Vector2& p : settings.mission.waypoints_m) p = point(p);
  for (AgentSettings& agent : settings.agents) {
    agent.initial_state = transformState(agent.initial_state, options);
    for (Vector2& p : agent.waypoints_m) p = point(p);
    if (options.mirror) agent.formation_offset_m.y() = -agent.formation_offset_m.y();
  }
  if (!options.name.empty()) {
    settings.name = options.name;
  } else {
    settings.name = base.name + "_rot" + numberText(options.rotation_rad * 180.0 / kPi) +
                    (options.mirror ? "_mirror" : "");
  }
  settings.description = base.description + " Transformed: " +
                         (options.mirror ? "mirrored (y -> -y), then " : "") + "rotated by " +
                         numberText(options.rotation_rad * 180.0 / kPi) +
                         " degrees about the origin (dnmpc-scenario transform).";
  validateScenario(settings);
  return {settings, {}};
}

double minimumStartSeparation(const ScenarioSettings& settings) {
  double separation_m = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < settings.agents.size(); ++a) {
    for (std::size_t b = a + 1; b < settings.agents.size(); ++b) {
      const State& p = settings.agents[a].initial_state;
      const State& q = settings.agents[b].initial_state;
      separation_m = std::min(separation_m, std::hypot(p(kX) - q(kX), p(kY) - q(kY)));
    }
  }
  return separation_m;
}

std::string scenarioFileText(const ScenarioSettings& settings, const std::string& command_line) {
  validateScenario(settings);
  std::string first_line = command_line;
  std::replace(first_line.begin(), first_line.end(), '\n', ' ');
  return "# Generated by: " + first_line + "\n" + scenarioToYaml(settings);
}

}  // namespace dnmpc::scenario

namespace dnmpc {

template <>
const std::vector<SettingName<scenario::FormationShape>>&
settingNameTable<scenario::FormationShape>() {
  using scenario::FormationShape;
  static const std::vector<SettingName<FormationShape>> table{{FormationShape::kWedge, "wedge"},
                                                              {FormationShape::kLine, "line"},
                                                              {FormationShape::kGrid, "grid"}};
  return table;
}

template <>
const std::vector<SettingName<scenario::FormationTopology>>&
settingNameTable<scenario::FormationTopology>() {
  using scenario::FormationTopology;
  static const std::vector<SettingName<FormationTopology>> table{
      {FormationTopology::kChain, "chain"},
      {FormationTopology::kKNearest, "k-nearest"},
      {FormationTopology::kAll, "all"}};
  return table;
}

}  // namespace dnmpc
