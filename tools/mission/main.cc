// dnmpc-mission: sends a new mission to a running fleet (docs/operations.md, "Changing the
// mission").
//   dnmpc-mission --scenario FILE [--domain D] [--partition P] [--keystore DIR] [--timeout-s S]
// The file is a scenario as the agents were started with, its mission (waypoints) and
// formation offsets changed: it is validated as any scenario, checked against the mission in
// force on dnmpc/mission (same leader and agents, same cruise speed), sent on
// dnmpc/mission_request with the next mission id, and the tool waits until the leader has
// taken it up. Exit codes: 0 taken up; 1 DDS or internal error; 2 bad command line, scenario,
// or a mission the fleet cannot take (nothing sent); 3 no fleet found, or the leader did not
// take it up in time.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "agent/daemon_protocol.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "common/dds/security.h"
#include "common/settings/scenario_graph.h"
#include "tools/cli/command_line.h"
#include "tools/cli/fleet_options.h"
#include "tools/cli/scenario_file.h"

namespace {

using Clock = std::chrono::steady_clock;

// The newest mission the leader published, waiting up to `until`.
bool newestMission(dnmpc::DdsReader<dnmpc::MissionMessage>& reader, Clock::time_point until,
                   dnmpc::MissionMessage* newest, bool* found) {
  std::vector<dnmpc::MissionMessage> missions;
  while (Clock::now() < until) {
    if (reader.waitForMessages(std::chrono::milliseconds(100))) {
      missions.clear();
      reader.take(&missions);
      for (const dnmpc::MissionMessage& m : missions) {
        if (!*found || m.mission_id >= newest->mission_id) *newest = m;
        *found = true;
      }
      return true;
    }
    if (*found) return false;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-mission: send a new mission (waypoints, formation offsets) to a running fleet; the "
      "leader takes it up and its followers follow"};
  std::string scenario_path;
  int domain_id = 0;
  std::string partition;
  std::string keystore;
  bool insecure = false;
  double timeout_s = 30.0;
  app.add_option("--scenario", scenario_path,
                 "scenario YAML: the fleet's, with the new mission.waypoints_m and "
                 "formation_offset_m")
      ->required();
  dnmpc::cli::addFleetOptions(app, &domain_id, &partition, &keystore, &insecure, "the operator",
                              "DDS partition of the fleet");
  app.add_option("--timeout-s", timeout_s,
                 "wait this long for the fleet, then for the leader to take the mission up")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  dnmpc::cli::applyConvention(
      app, "dnmpc-mission",
      {"the leader took the mission up", "DDS or internal error",
       "command line, scenario, or a mission the fleet cannot take (nothing sent)",
       "no fleet found, or the leader did not take the mission up in time", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  try {
    const auto loaded =
        dnmpc::cli::loadValidScenario("dnmpc-mission", scenario_path, ", nothing sent");
    if (!loaded) return 2;
    const dnmpc::ScenarioSettings& scenario = *loaded;
    if (dnmpc::leaderId(scenario) < 0) {
      std::cerr << "dnmpc-mission: scenario '" << scenario.name
                << "' has no leader: there is no mission to change; nothing sent\n";
      return 2;
    }
    dnmpc::MissionRequest request;
    request.mission = dnmpc::missionFromScenario(scenario);

    dnmpc::ParticipantOptions options = dnmpc::participantOptionsFromEnvironment(
        domain_id, dnmpc::missionToolParticipantName(partition));
    options.partition = partition;
    options.keystore = keystore;
    options.insecure = insecure;
    options.identity = dnmpc::kOperatorIdentity;
    dnmpc::DdsParticipant participant(options);
    dnmpc::DdsReader<dnmpc::MissionMessage> mission_reader(participant);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
    dnmpc::MissionMessage current;
    bool found = false;
    while (newestMission(mission_reader, deadline, &current, &found)) {
      // All that the transient-local history holds, then the newest of it.
    }
    if (!found) {
      std::cerr << "dnmpc-mission: no mission on dnmpc/mission after " << timeout_s
                << " s: is the fleet's leader running (same --domain and --partition)? nothing "
                   "sent\n";
      return 3;
    }
    request.mission.mission_id = current.mission_id + 1;
    const std::string problem = dnmpc::missionChangeProblem(current, request.mission);
    if (!problem.empty()) {
      std::cerr << "dnmpc-mission: the fleet cannot take this mission, nothing sent: " << problem
                << "\n";
      return 2;
    }
    dnmpc::DdsWriter<dnmpc::MissionRequest> request_writer(participant);
    const auto left = deadline - Clock::now();
    if (request_writer.waitForMatchedReaders(
            1, std::chrono::duration_cast<std::chrono::milliseconds>(left)) < 1) {
      std::cerr << "dnmpc-mission: the leader does not read mission requests (an older "
                   "dnmpc-agent, or no permission?); nothing sent\n";
      return 3;
    }
    if (!request_writer.write(request)) {
      std::cerr << "dnmpc-mission: the request could not be written\n";
      return 1;
    }
    std::fprintf(stderr, "dnmpc-mission: sent mission %llu (%zu waypoints) to leader %d\n",
                 static_cast<unsigned long long>(request.mission.mission_id),
                 request.mission.waypoints_m.size(), request.mission.leader_id);
    dnmpc::MissionMessage taken;
    bool any = false;
    while (Clock::now() < deadline) {
      if (newestMission(mission_reader, deadline, &taken, &any) &&
          taken.mission_id >= request.mission.mission_id) {
        std::printf("mission %llu taken up by leader %d at t = %.1f s\n",
                    static_cast<unsigned long long>(taken.mission_id), taken.leader_id,
                    static_cast<double>(taken.effective_ns) * 1e-9);
        return 0;
      }
    }
    std::cerr << "dnmpc-mission: the leader did not take mission " << request.mission.mission_id
              << " up within " << timeout_s << " s (its log says why)\n";
    return 3;
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-mission: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-mission: " << error.what() << "\n";
    return 1;
  }
}
