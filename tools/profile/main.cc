// dnmpc-profile: writes the Fast DDS profile of one host of the fleet (docs/multi-host.md). Every
// dnmpc program on that host then reads it:
//   dnmpc-profile --address 10.0.0.2 --peer 10.0.0.3 --peer 10.0.0.4 --out host.xml
//   FASTRTPS_DEFAULT_PROFILES_FILE=host.xml dnmpc-agent ...
// With --discovery server the host's participant is Fast DDS's discovery server (run it in
// dnmpc-record); with --discovery client --server-address S the participant asks S only.
// Exit codes: 0 written; 2 bad command line (nothing written); 1 the file cannot be written.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/cli/command_line.h"
#include "tools/profile/participant_profile.h"

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-profile: write the Fast DDS XML profile of one host of the fleet: UDPv4 on one "
      "interface address alone, unicast locators and unicast peers (nothing multicast), with "
      "simple discovery or a discovery server. Use it with FASTRTPS_DEFAULT_PROFILES_FILE=FILE"};
  dnmpc::ProfileOptions options;
  std::string discovery = "simple";
  std::string out_path;
  unsigned server_port = dnmpc::kDefaultDiscoveryServerPort;
  app.add_option("--address", options.address,
                 "this host's IPv4 address: the only interface used, the address announced")
      ->capture_default_str();
  app.add_option("--peer", options.peers,
                 "simple discovery: another host's IPv4 address (repeat the option, or give a "
                 "comma-separated list); this host's own address is always a peer")
      ->delimiter(',');
  app.add_option("--discovery", discovery,
                 "simple (announce to the peers), server (this participant is the discovery "
                 "server on --address:--server-port) or client (ask the server only)")
      ->capture_default_str();
  app.add_option("--server-address", options.server_address,
                 "client: the discovery server's IPv4 address (default: --address)");
  app.add_option("--server-port", server_port, "the discovery server's UDP port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app.add_option("--participants-per-host", options.participants_per_host,
                 "simple discovery: participant ids announced to on each peer host (one per "
                 "dnmpc program running there)")
      ->capture_default_str();
  app.add_option("--out", out_path, "write the profile here (default: standard output)");
  dnmpc::cli::applyConvention(app, "dnmpc-profile",
                              {"the profile was written", "the file cannot be written",
                               "command line (nothing written)", "", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  std::string xml;
  try {
    options.discovery = dnmpc::discoveryRoleFromText(discovery);
    options.server_port = static_cast<std::uint16_t>(server_port);
    if (options.discovery != dnmpc::DiscoveryRole::kSimple && !options.peers.empty()) {
      throw std::invalid_argument(
          "--peer is for simple discovery; with a discovery server the server is the only "
          "peer (--server-address)");
    }
    if (options.discovery != dnmpc::DiscoveryRole::kClient && !options.server_address.empty()) {
      throw std::invalid_argument(
          "--server-address is for --discovery client (a server listens on --address)");
    }
    xml = dnmpc::participantProfileXml(options);
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-profile: " << error.what() << "\n";
    return 2;
  }
  if (out_path.empty()) {
    std::cout << xml;
    return 0;
  }
  std::ofstream out(out_path);
  out << xml;
  out.close();
  if (!out) {
    std::cerr << "dnmpc-profile: cannot write '" << out_path << "'\n";
    return 1;
  }
  return 0;
}
