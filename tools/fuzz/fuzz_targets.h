// Fuzz targets for the inputs the network and users control: a trajectory packet as it reaches
// an agent (validation, decoding, plausibility, relays) and a scenario file (the YAML loader).
// Each takes arbitrary bytes and checks the contract; a violated contract aborts (a finding),
// anything else returns normally. Driven by libFuzzer (tools/fuzz.sh, clang) or by the seeded
// mutation runner of the test suite (tests/tools/fuzz).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dnmpc::fuzz {

// The bytes become a TrajectoryPacket (ids, hop, sequence, stamps, codec id, sample time,
// horizon, payload and normalisation floats; lengths from the bytes), received by agent 2 of
// paper_weak at a fixed time. Contract: no exception, no crash, exactly one accepted or dropped
// event for the packet (plus one relayed event when an accepted leader plan is relayed), a
// drop always with a reason, and every accepted plan decodes to finite states. Returns the
// verdict ("accepted" or the drop reason up to its first ':') for coverage statistics.
std::string fuzzPacket(const std::uint8_t* data, std::size_t size);

// The bytes as a scenario file's text. Contract: parseScenario returns a scenario that
// validates, or throws ScenarioError (a message naming the key); nothing else. Returns whether
// it loaded.
bool fuzzScenario(const std::uint8_t* data, std::size_t size);

// The bytes fuzzPacket reads as a genuine packet: agent 1's straight plan in the raw codec,
// stamped at the fuzz time (a good seed for mutations).
std::vector<std::uint8_t> genuinePacketBytes();

}  // namespace dnmpc::fuzz
