// How every dnmpc program's main parses its command line: usage errors exit 2, --help 0. The
// fleet's DDS options: fleet_options.h; a scenario file that must be valid: scenario_file.h.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace dnmpc::cli {

// app.parse; on a parse error CLI11's message (or the help) is printed and the exit code is
// returned: 0 for --help, 2 for a usage error. Empty when parsing succeeded.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace dnmpc::cli
