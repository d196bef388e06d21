// YAML scenario files (target dnmpc_settings_yaml). A key is the field name of
// scenario_settings.h; enums are strings (role: leader | follower | independent, ...), vectors
// are sequences (initial_state: 6 numbers, formation_offset_m: 2, waypoints_m: [[x, y], ...]),
// missing keys keep the struct defaults and agents[i].vehicle is optional. Every error is a
// ScenarioError "source:line: key.path: what was wrong, what was expected"; the loaded settings
// have passed validateScenario.
#pragma once

#include <string>
#include <vector>

#include "common/settings/scenario_error.h"
#include "common/settings/scenario_keys.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// Reads and validates a scenario file; the path is the source name in messages.
ScenarioSettings loadScenarioFile(const std::string& path);
// Parses and validates YAML text; source_name (e.g. a file name) prefixes the messages.
ScenarioSettings parseScenario(const std::string& yaml_text, const std::string& source_name);
// Every field written out explicitly, numbers in their shortest exact form, so that
// parseScenario(scenarioToYaml(s)) equals s: the run directory's "scenario as run".
std::string scenarioToYaml(const ScenarioSettings& settings);
// Every key the loader accepts, from the same field tables that read and write them, in file
// order (a mapping's keys after it; an agent's as agents[].KEY), each with its type, default
// and documentation: the source of docs/scenario-format.md.
std::vector<ScenarioKey> scenarioKeys();

}  // namespace dnmpc
