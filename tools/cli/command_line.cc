#include "tools/cli/command_line.h"

#include "tools/cli/version.h"

namespace dnmpc::cli {
namespace {

std::string line(int code, const std::string& meaning, const std::string& note) {
  return "  " + std::to_string(code) + "  " + meaning + (note.empty() ? "" : ": " + note) + "\n";
}

void setFooter(CLI::App& app, const std::string& footer) {
  app.footer(footer);
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    setFooter(*command, footer);
  }
}

}  // namespace

std::string exitCodeFooter(const ExitCodeNotes& notes) {
  std::string footer = "Exit codes:\n";
  footer += line(kExitSuccess, "success", notes.success);
  footer += line(kExitFailure, "the run failed", notes.failure);
  footer += line(kExitBadInput, "bad usage or bad input", notes.bad_input);
  if (!notes.timeout.empty()) footer += line(kExitTimeout, "timeout", notes.timeout);
  footer += notes.other;
  footer += "Errors go to stderr, prefixed with the program's name (docs/cli.md).";
  return footer;
}

void applyConvention(CLI::App& app, const std::string& program, const ExitCodeNotes& notes) {
  app.name(program);  // the usage line names the program, not the path it was started by
  app.set_version_flag("--version", versionLine(program), "Print the version and exit");
  setFooter(app, exitCodeFooter(notes));
  app.failure_message([program](const CLI::App* failed, const CLI::Error& error) {
    return program + ": " + CLI::FailureMessage::simple(failed, error);
  });
}

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? kExitSuccess : kExitBadInput;
  }
  return std::nullopt;
}

std::string notApplicable(const std::string& program, const std::string& option,
                          const std::string& context, const std::string& why) {
  return program + ": " + option + " does not apply with " + context +
         (why.empty() ? "" : ": " + why);
}

}  // namespace dnmpc::cli
