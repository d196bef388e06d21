// dnmpc-keys: makes the DDS Security keystore of a scenario (tools/keys/keystore.h), and one
// host's part of it.
//   dnmpc-keys init DIR --scenario FILE [--days N] [--quiet]
//   dnmpc-keys export KEYSTORE HOST_DIR --identity NAME [--identity NAME ...]
// Then: dnmpc-agent --keystore DIR ..., dnmpc-record --keystore DIR ..., or dnmpc-launch
// --secure (a keystore of its own in the run directory).
// Exit codes (the footer of --help, docs/cli.md): 0 done, 1 openssl failed or a file could not be
// written, 2 a bad command line, scenario, identity, or a directory that is not empty.
#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tools/cli/command_line.h"
#include "tools/cli/scenario_file.h"
#include "tools/keys/keystore.h"

namespace {

// The keystore's messages name the program already (dnmpc-launch --secure shows them too).
std::string prefixed(const std::string& message) {
  const std::string prefix = "dnmpc-keys: ";
  return message.rfind(prefix, 0) == 0 ? message : prefix + message;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-keys: the DDS Security keystore of a scenario (identity and permissions "
      "CAs, one certificate and signed permissions per agent, the recorder, the operator, the "
      "simulator and one driver per vehicle), and one host's part of it"};
  app.require_subcommand(1);
  CLI::App* init = app.add_subcommand("init", "make a keystore in a new or empty directory");
  std::string directory;
  std::string scenario_path;
  dnmpc::KeystoreOptions options;
  init->add_option("DIR", directory, "keystore directory (must not exist or be empty)")->required();
  init->add_option("--scenario", scenario_path, "scenario YAML whose agents get identities")
      ->required()
      ->check(CLI::ExistingFile);
  init->add_option("--days", options.validity_days, "certificate validity")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str();
  init->add_flag("--quiet", options.quiet, "no progress lines");
  CLI::App* host = app.add_subcommand(
      "export",
      "write one host's directory: the CA certificates, the governance, its identities and "
      "(for an agent) every agent's certificate; never the CAs' keys");
  std::string keystore;
  std::string host_directory;
  std::vector<std::string> identities;
  host->add_option("KEYSTORE", keystore, "keystore made by dnmpc-keys init")
      ->required()
      ->check(CLI::ExistingDirectory);
  host->add_option("HOST_DIR", host_directory, "the host's directory (must not exist or be empty)")
      ->required();
  host->add_option("--identity", identities,
                   "an identity the host runs: agent_<id>, recorder, operator, simulator, "
                   "driver_<id> (repeatable)")
      ->required();
  dnmpc::cli::applyConvention(
      app, "dnmpc-keys",
      {"the keystore (or the host's directory) was made",
       "openssl failed or a file could not be written",
       "command line, scenario, an identity the keystore lacks, or a directory that is not empty",
       "", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  try {
    if (host->parsed()) {
      dnmpc::exportHostKeystore(keystore, host_directory, identities);
      std::cerr << "dnmpc-keys: " << host_directory << " holds " << identities.size()
                << " identities of " << keystore << " and no CA key\n";
      return 0;
    }
    const auto loaded = dnmpc::cli::loadValidScenario("dnmpc-keys", scenario_path);
    if (!loaded) return 2;
    const dnmpc::ScenarioSettings& scenario = *loaded;
    dnmpc::createKeystore(directory, dnmpc::keystoreIdentities(scenario), options);
    return 0;
  } catch (const std::invalid_argument& error) {
    std::cerr << prefixed(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << prefixed(error.what()) << "\n";
    return 1;
  }
}
