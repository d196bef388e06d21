// The scenario file a program is given: loaded and validated, or a message and exit code 2.
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc::cli {

// The scenario at `path`, validated; on a ScenarioError "PROGRAM: bad scenario[NOTE]: what" on
// stderr and nothing returned (the caller exits 2).
inline std::optional<ScenarioSettings> loadValidScenario(const std::string& program,
                                                         const std::string& path,
                                                         const std::string& note = "") {
  try {
    ScenarioSettings scenario = loadScenarioFile(path);
    validateScenario(scenario);
    return scenario;
  } catch (const ScenarioError& error) {
    std::cerr << program << ": bad scenario" << note << ": " << error.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace dnmpc::cli
