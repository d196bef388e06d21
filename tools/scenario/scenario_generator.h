// Scenario generators behind `dnmpc-scenario` (and `dnmpc-bench collision`): settings built in
// code on top of a base scenario, validated with validateScenario, and written with
// scenarioToYaml so the loader accepts every file they produce.
//
// randomCrossing: N independent agents on a circle of radius R (ids 1..N). Agent i starts at
// angle rotation + 2 pi i / N + jitter and radius R + radial jitter, and flies at
// mission.cruise_speed_mps to its antipode, itself jittered the same way, so the paths pass near
// (not exactly through) the centre: waypoints_m = [start, goal], initial_state on the start
// point heading at the goal at cruise speed, all-to-all in_neighbours. The rotation is uniform
// in [0, 2 pi); the jitters are uniform within +-10 % of the angular spacing and +-5 % of R. The
// generated duration (longest path / cruise speed + duration_margin_s) replaces the base's.
// Everything else (horizon, weights, constraints, delay, codec, collision, cruise speed) is the
// base's; its agents and mission waypoints are dropped.
//
// formation: a leader (id 1, the base's mission waypoints) and N - 1 followers (ids 2..N) whose
// formation offsets, in the leader's body frame (x forward, y left), come from the shape:
//   wedge: a V behind the leader, arms 30 degrees off its backward axis (the paper's triangle),
//          followers alternating left and right, `spacing` apart along each arm;
//   line:  line abreast, alternating left and right of the leader, `spacing` apart;
//   grid:  rows of ceil(sqrt(N)) agents `spacing` apart behind one another, the leader at the
//          front left corner.
// Ids go front to back (and from the centre outwards), so "ahead of" an agent means a smaller
// id. Topology: chain (follower i hears agent i - 1), k-nearest (each follower hears the k
// agents ahead of it that are nearest to its offset, ties to the smaller id), all (everybody
// hears everybody, the leader too); in chain and k-nearest the leader hears nobody. Initial
// states lie at the offsets placed at the leader's first waypoint along the first segment,
// moving at cruise speed, each displaced by a seeded perturbation (position within
// min(2 m, 0.4 (spacing - R_min)), heading within +-0.05 rad). The base's duration is kept.
//
// Bad options are a ScenarioGeneratorError naming the option as the CLI spells it (--agents, ...),
// the value and what was expected.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/settings/scenario_settings.h"
#include "common/settings/setting_names.h"

namespace dnmpc::scenario {

// A bad generator option (user input). option() is the CLI flag, e.g. "--agents".
class ScenarioGeneratorError : public std::invalid_argument {
 public:
  ScenarioGeneratorError(std::string option, const std::string& message)
      : std::invalid_argument(message), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

inline constexpr int kMaxGeneratedAgents = 1000;

struct RandomCrossingOptions {
  int agents = 4;                  // N >= 2
  double radius_m = 30.0;          // R of the start circle
  std::uint64_t seed = 1;          // rotation and jitters
  std::string name;                // empty: random_crossing_n<N>_r<R>_s<seed>
  double duration_margin_s = 10.0; // added to the longest straight-line time
};

enum class FormationShape { kWedge, kLine, kGrid };
enum class FormationTopology { kChain, kKNearest, kAll };

// Names: wedge, line, grid and chain, k-nearest, all (their tables: settingNameTable below).
// Throw ScenarioGeneratorError naming --shape / --topology and the accepted names.
FormationShape formationShapeFromName(const std::string& name);
FormationTopology formationTopologyFromName(const std::string& name);

struct FormationOptions {
  int agents = 5;                  // N >= 2: the leader and N - 1 followers
  FormationShape shape = FormationShape::kWedge;
  FormationTopology topology = FormationTopology::kChain;
  int k = 2;                       // k-nearest only (>= 1; fewer when fewer are ahead)
  std::uint64_t seed = 1;          // initial-state perturbation
  double spacing_m = -1.0;         // >= 1.5 R_min; < 0: 3 R_min (the paper's 15 m for 5 m)
  std::string name;                // empty: formation_<shape>_<topology>_n<N>_s<seed>
};

// A generated scenario (validated) and notes worth telling the user (e.g. a relay chain so long
// that the leader's plan can outlive delay.loss_threshold_s).
struct GeneratedScenario {
  ScenarioSettings settings;
  std::vector<std::string> warnings;
};

// Throw ScenarioGeneratorError for bad options, including a radius too small for N agents to
// start collision.safety_radius_m apart whatever the jitter.
GeneratedScenario randomCrossing(const ScenarioSettings& base, const RandomCrossingOptions& options);
GeneratedScenario formation(const ScenarioSettings& base, const FormationOptions& options);

// A rigid motion of the plane applied to a whole scenario: first the mirror (y -> -y), then the
// rotation about the origin. Initial states (positions, velocities, headings, yaw rates), the
// mission's and the agents' waypoints move; formation offsets stay (they are in the leader's
// body frame; the mirror flips their y). Everything else is the base's. A controller that does
// not depend on the compass direction flies the transformed scenario as the original,
// transformed (the pass-on-the-right rule of collision.mode = constraints is, by design, not
// mirror symmetric).
struct TransformOptions {
  double rotation_rad = 0.0;  // counter-clockwise, finite
  bool mirror = false;
  std::string name;           // empty: <base name>_rot<degrees>[_mirror]
};

// Throws ScenarioGeneratorError naming --rotate-deg for a non-finite rotation.
GeneratedScenario transformScenario(const ScenarioSettings& base, const TransformOptions& options);

// The same transform on a state (x, vx, y, vy, theta, omega), for comparing runs.
State transformState(const State& state, const TransformOptions& options);

// Smallest distance between two agents' initial positions (infinity for fewer than two agents).
double minimumStartSeparation(const ScenarioSettings& settings);

// The file: one comment line "# Generated by: <command_line>", then scenarioToYaml(settings).
// Validates the settings first (validateScenario).
std::string scenarioFileText(const ScenarioSettings& settings, const std::string& command_line);

}  // namespace dnmpc::scenario

namespace dnmpc {
template <>
const std::vector<SettingName<scenario::FormationShape>>&
settingNameTable<scenario::FormationShape>();
template <>
const std::vector<SettingName<scenario::FormationTopology>>&
settingNameTable<scenario::FormationTopology>();
}  // namespace dnmpc
