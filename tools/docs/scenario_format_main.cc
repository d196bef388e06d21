// dnmpc-scenario-format: writes docs/scenario-format.md (tools/docs/scenario_format.h) to stdout
// or --out FILE.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <string>

#include "common/settings/scenario_yaml.h"
#include "tools/cli/command_line.h"
#include "tools/docs/scenario_format.h"

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-scenario-format: the scenario file's keys as docs/scenario-format.md, "
      "generated from the loader's field tables"};
  std::string out_path;
  app.add_option("--out", out_path, "file to write (default: standard output)");
  dnmpc::cli::applyConvention(app, "dnmpc-scenario-format",
                              {"written", "the file could not be written", "command line", "", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  const std::string page = dnmpc::docs::scenarioFormatMarkdown(dnmpc::scenarioKeys());
  if (out_path.empty()) {
    std::cout << page << std::flush;
    return std::cout ? 0 : 1;
  }
  std::ofstream file(out_path);
  file << page;
  file.close();
  if (!file) {
    std::cerr << "dnmpc-scenario-format: cannot write " << out_path << "\n";
    return 1;
  }
  return 0;
}
