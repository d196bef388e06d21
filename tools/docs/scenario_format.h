// docs/scenario-format.md: every key of the scenario file with its type, unit, default,
// accepted values and meaning, rendered from scenarioKeys() (common/settings/scenario_yaml.h),
// which lists the loader's own field tables.
#pragma once

#include <string>
#include <vector>

#include "common/settings/scenario_keys.h"

namespace dnmpc::docs {

// The command that regenerates the page, as the page and its test's failure message say it.
inline constexpr const char* kScenarioFormatCommand =
    "build/tools/docs/dnmpc-scenario-format > docs/scenario-format.md";

// The markdown page for these keys (scenarioKeys() for the real one).
std::string scenarioFormatMarkdown(const std::vector<ScenarioKey>& keys);

}  // namespace dnmpc::docs
