// Semantic checks of a scenario, shared by the YAML loader and programs that build settings in
// code. Everything that does not need the YAML text is checked here; the YAML layer adds the
// file name and line to the key path of the error.
#pragma once

#include "common/settings/scenario_error.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// Throws ScenarioError with the key path of the first problem found (e.g.
// "agents[2].in_neighbours[0]"): non-finite numbers; non-positive sample time, duration,
// vehicle parameters, limits or safety radius; N_p < 1, N_c < 1 or N_c > N_p; negative weights
// or delays; max_delay < min_delay; design_margin <= 1; duplicate or
// negative agent ids; unknown, self or duplicate neighbours; no leader while there are
// followers or more than one leader; a leader with a nonzero formation offset; own waypoints on
// a non-independent agent; an independent agent with fewer than two waypoints; fewer than two
// mission waypoints when there is a leader; equal consecutive waypoints; cruise speed <= 0 or
// >= max speed; a follower that cannot receive the leader's plan, directly or through relays.
void validateScenario(const ScenarioSettings& settings);

}  // namespace dnmpc
