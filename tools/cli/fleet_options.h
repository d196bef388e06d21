// The command-line options with which every participant of a fleet joins it.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "common/dds/participant.h"

namespace dnmpc::cli {

// --domain, --partition, --keystore and --insecure as every participant of a fleet takes them;
// `role` completes "DDS Security: authenticate as ROLE of this keystore (dnmpc-keys init)".
// --insecure: ParticipantOptions::insecure (a profile beyond loopback without a keystore).
inline void addFleetOptions(CLI::App& app, int* domain_id, std::string* partition,
                            std::string* keystore, bool* insecure, const std::string& role,
                            const std::string& partition_help = "DDS partition of the run") {
  app.add_option("--domain", *domain_id, "DDS domain id")
      ->check(CLI::Range(0, kDdsMaxDomainId))
      ->capture_default_str();
  app.add_option("--partition", *partition, partition_help);
  app.add_option("--keystore", *keystore,
                 "DDS Security: authenticate as " + role + " of this keystore (dnmpc-keys init)")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--insecure", *insecure,
               "run without --keystore although the Fast DDS profile reaches beyond loopback "
               "(refused otherwise); a warning says so at every start");
}

// dnmpc-agent's --plan-delivery ("reliable", "best-effort"; left empty: the mode's default),
// which dnmpc-launch passes on to every agent; `prefix` starts the help ("multi-process: ").
inline void addPlanDeliveryOption(CLI::App& app, std::string* plan_delivery,
                                  const std::string& prefix = "") {
  app.add_option("--plan-delivery", *plan_delivery,
                 prefix +
                     "how an agent receives its neighbours' plans: reliable (a lost plan is "
                     "repaired) or best-effort (it is not, and the next replaces it); default: "
                     "reliable in lockstep, which needs it, best-effort in real time")
      ->check(CLI::IsMember({"reliable", "best-effort"}));
}

}  // namespace dnmpc::cli
