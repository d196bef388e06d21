// One agent's trajectory bus in its own process, for the two-process tests: waits for its
// peer, exchanges packets, prints how long discovery and the first sample took.
//   dds_discovery_peer DOMAIN PARTITION AGENT_ID PEER_ID START_DELAY_MS TIMEOUT_MS
// Prints "created_ms=.. discovered_ms=.. matched_ms=.. first_sample_ms=.." (milliseconds from
// its own start, after the start delay); exit 0
// when the peer's packet arrived, 1 on timeout, 2 on bad arguments or a DDS error.
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "common/dds/dds_trajectory_bus.h"

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string peerName(int agent_id, const std::string& partition) {
  return "peer_" + std::to_string(agent_id) + "_" + partition;
}

int run(int domain_id, const std::string& partition, int agent_id, int peer_id,
        std::chrono::milliseconds timeout) {
  const Clock::time_point start = Clock::now();
  const Clock::time_point deadline = start + timeout;
  dnmpc::ParticipantOptions options;
  options.domain_id = domain_id;
  options.partition = partition;
  options.name = peerName(agent_id, partition);
  dnmpc::DdsParticipant participant(options);
  dnmpc::DdsTrajectoryBus bus(participant, agent_id, {peer_id});
  const double created_ms = millisecondsSince(start);

  const bool discovered =
      participant.waitForParticipants({peerName(peer_id, partition)}, timeout).empty();
  const double discovered_ms = millisecondsSince(start);
  // Plans travel in per-sender partitions: the peer's writer matches our reader, our writer
  // the peer's reader (each hears the other only).
  const bool matched = discovered && bus.waitForMatchedWriters(1, deadline - Clock::now()) >= 1 &&
                       bus.waitForMatchedReaders(1, deadline - Clock::now()) >= 1;
  const double matched_ms = millisecondsSince(start);

  dnmpc::TrajectoryPacket packet;
  packet.origin_id = agent_id;
  packet.sender_id = agent_id;
  packet.trajectory.payload.assign(84, 1.0f);
  packet.trajectory.normalisation.assign(12, 1.0f);
  std::vector<dnmpc::TrajectoryPacket> received;
  double first_sample_ms = -1.0;
  // Keep publishing a while after the first receipt so that the peer gets ours too.
  Clock::time_point stop_at = deadline;
  while (matched && Clock::now() < stop_at) {
    ++packet.sequence;
    bus.publish(packet);
    bus.receive(&received);
    if (first_sample_ms < 0 && !received.empty()) {
      first_sample_ms = millisecondsSince(start);
      stop_at = std::min(deadline, Clock::now() + std::chrono::milliseconds(300));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("created_ms=%.1f discovered_ms=%.1f matched_ms=%.1f first_sample_ms=%.1f\n",
              created_ms, discovered_ms, matched_ms, first_sample_ms);
  return first_sample_ms >= 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s DOMAIN PARTITION AGENT_ID PEER_ID START_DELAY_MS TIMEOUT_MS\n",
                 argv[0]);
    return 2;
  }
  try {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::stoi(argv[5])));
    return run(std::stoi(argv[1]), argv[2], std::stoi(argv[3]), std::stoi(argv[4]),
               std::chrono::milliseconds(std::stoi(argv[6])));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "dds_discovery_peer: %s\n", error.what());
    return 2;
  }
}
