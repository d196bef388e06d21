// The command-line convention of every dnmpc program (docs/cli.md):
// - --help (exit 0) and --version: "PROGRAM VERSION (git REVISION)" on stdout (exit 0);
// - exit codes 0 success, 1 the run itself failed, 2 bad usage or bad input (a bad scenario
//   included), 3 timeout; each program's --help ends with them (its footer);
// - every error goes to stderr as "PROGRAM: what was wrong", CLI11's usage errors included.
// A main: CLI::App app{...}; add options and subcommands; applyConvention(app, ...);
// if (const auto code = parse(app, argc, argv)) return *code; ...
// The fleet's DDS options: fleet_options.h; a scenario file that must be valid: scenario_file.h.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace dnmpc::cli {

enum ExitCode : int {
  kExitSuccess = 0,
  kExitFailure = 1,   // the run itself failed (solver, DDS, a file that cannot be written, ...)
  kExitBadInput = 2,  // bad usage or bad input: command line, scenario, run directory, ...
  kExitTimeout = 3,   // what the program waited for did not come in time
};

// What each exit code means for one program, appended to the generic meaning in its --help
// footer. An empty `timeout`: the program has no timeout and never exits 3.
struct ExitCodeNotes {
  std::string success;
  std::string failure;
  std::string bad_input;
  std::string timeout;
  std::string other;  // further codes, as footer lines ("  130  interrupted ...\n")
};

// The footer of `program`'s --help: "Exit codes:" and one line per code.
std::string exitCodeFooter(const ExitCodeNotes& notes);

// Adds --version, the exit-code footer (to the app and each of its subcommands, so call it after
// adding them) and the "PROGRAM: " prefix of CLI11's error messages.
void applyConvention(CLI::App& app, const std::string& program, const ExitCodeNotes& notes);

// app.parse; on a parse error CLI11's message (or the help, or the version) is printed and the
// exit code is returned: 0 for --help and --version, 2 for a usage error. Empty when parsing
// succeeded.
std::optional<int> parse(CLI::App& app, int argc, char** argv);

// "PROGRAM: OPTION does not apply with CONTEXT" for an option given where it means nothing
// (e.g. dnmpc-launch --secure with --in-process); the caller exits 2.
std::string notApplicable(const std::string& program, const std::string& option,
                          const std::string& context, const std::string& why = "");

}  // namespace dnmpc::cli
