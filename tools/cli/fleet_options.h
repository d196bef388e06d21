// The command-line options with which every participant of a fleet joins it.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "common/dds/participant.h"

namespace dnmpc::cli {

// --domain, --partition and --keystore as every participant of a fleet takes them; `role`
// completes "DDS Security: authenticate as ROLE of this keystore (dnmpc-keys init)".
inline void addFleetOptions(CLI::App& app, int* domain_id, std::string* partition,
                            std::string* keystore, const std::string& role,
                            const std::string& partition_help = "DDS partition of the run") {
  app.add_option("--domain", *domain_id, "DDS domain id")
      ->check(CLI::Range(0, kDdsMaxDomainId))
      ->capture_default_str();
  app.add_option("--partition", *partition, partition_help);
  app.add_option("--keystore", *keystore,
                 "DDS Security: authenticate as " + role + " of this keystore (dnmpc-keys init)")
      ->check(CLI::ExistingDirectory);
}

}  // namespace dnmpc::cli
