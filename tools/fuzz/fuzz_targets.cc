#include "tools/fuzz/fuzz_targets.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "agent/agent_core.h"
#include "common/codec/decoded_trajectory.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc::fuzz {
namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// Reads fixed-size values off the front of the bytes; zeros once they run out.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <typename T>
  T take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size_ - std::min(size_, at_));
    if (n > 0) std::memcpy(&value, data_ + at_, n);
    at_ += sizeof(T);
    return value;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// Appends the bytes of a value (the inverse of ByteReader::take).
template <typename T>
void put(std::vector<std::uint8_t>* out, T value) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
  out->insert(out->end(), bytes, bytes + sizeof(T));
}

constexpr std::int64_t kNow_ns = 10'000'000'000;  // the receiver's clock
constexpr std::uint16_t kMaxFloats = 4096;         // per sequence (the real limit is the type's)

const ScenarioSettings& paperWeak() {
  static const ScenarioSettings scenario = [] {
    const char* root = std::getenv("DNMPC_SOURCE_DIR");
    return loadScenarioFile(std::string(root != nullptr ? root : ".") +
                            "/scenarios/paper_weak.yaml");
  }();
  return scenario;
}

// The packet the bytes describe (see fuzzPacket).
TrajectoryPacket packetFrom(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  TrajectoryPacket packet;
  packet.origin_id = in.take<std::int32_t>();
  packet.sender_id = in.take<std::int32_t>();
  packet.hop_count = in.take<std::int32_t>();
  packet.sequence = in.take<std::uint64_t>();
  packet.trajectory.stamp_ns = in.take<std::int64_t>();
  const std::int64_t offset_ns = in.take<std::int64_t>();
  packet.sent_ns = static_cast<std::int64_t>(static_cast<std::uint64_t>(packet.trajectory.stamp_ns) +
                                             static_cast<std::uint64_t>(offset_ns));  // wraps
  packet.trajectory.codec = static_cast<CodecKind>(in.take<std::uint8_t>());
  packet.trajectory.sample_time_s = in.take<double>();
  packet.trajectory.horizon_steps = in.take<std::int32_t>();
  packet.trajectory.error_bound_m = in.take<float>();
  const std::uint16_t payload = std::min(in.take<std::uint16_t>(), kMaxFloats);
  const std::uint16_t normalisation = std::min(in.take<std::uint16_t>(), kMaxFloats);
  packet.trajectory.payload.resize(payload);
  for (float& f : packet.trajectory.payload) f = in.take<float>();
  packet.trajectory.normalisation.resize(normalisation);
  for (float& f : packet.trajectory.normalisation) f = in.take<float>();

  return packet;
}

}  // namespace

std::vector<std::uint8_t> genuinePacketBytes() {
  std::vector<std::uint8_t> out;
  put<std::int32_t>(&out, 1);        // origin
  put<std::int32_t>(&out, 1);        // sender
  put<std::int32_t>(&out, 0);        // hop
  put<std::uint64_t>(&out, 100);     // sequence
  put<std::int64_t>(&out, kNow_ns - 200'000'000);  // stamp
  put<std::int64_t>(&out, 0);        // sent - stamp
  put<std::uint8_t>(&out, static_cast<std::uint8_t>(CodecKind::kRaw));
  put<double>(&out, 0.1);            // sample time
  put<std::int32_t>(&out, 50);       // horizon
  put<float>(&out, 0.01f);           // error bound
  put<std::uint16_t>(&out, 6 * 51);  // payload floats
  put<std::uint16_t>(&out, 0);       // normalisation floats
  for (int k = 0; k <= 50; ++k) {
    const float state[6] = {static_cast<float>(0.3 * k), 3.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    for (float v : state) put<float>(&out, v);
  }
  return out;
}

std::string fuzzPacket(const std::uint8_t* data, std::size_t size) {
  // A fresh agent per input, so that an input's verdict depends on its bytes alone (libFuzzer
  // replays single inputs), with the genuine plans of its in-neighbours already known: a
  // forgery then meets the sequence and plausibility checks of a running agent.
  static const std::vector<TrajectoryPacket> known = [] {
    const std::vector<std::uint8_t> genuine = genuinePacketBytes();
    std::vector<TrajectoryPacket> plans;
    for (int origin : {1, 3}) {
      plans.push_back(packetFrom(genuine.data(), genuine.size()));
      plans.back().origin_id = origin;
      plans.back().sender_id = origin;
      plans.back().sequence = 50;
    }
    return plans;
  }();
  AgentCore core(paperWeak(), 2, std::make_unique<IpoptSolver>());
  {
    AgentStepOutput warm_up;
    core.receive(known, kNow_ns, &warm_up);
  }
  const TrajectoryPacket packet = packetFrom(data, size);
  // The decoder alone: a trajectory or an error, and a trajectory samples finitely or not at
  // all (plausibility is the receiver's job, finiteness of a decoded sample is not promised).
  try {
    (void)decodeTrajectory(packet.trajectory);
  } catch (const std::exception& error) {
    finding(std::string("decodeTrajectory threw: ") + error.what());
  }
  AgentStepOutput out;
  try {
    core.receive({packet}, kNow_ns, &out);
  } catch (const std::exception& error) {
    finding(std::string("AgentCore::receive threw: ") + error.what());
  }
  int verdicts = 0;
  for (const PacketEvent& e : out.events) {
    if (e.kind == PacketEventKind::kAccepted || e.kind == PacketEventKind::kDropped) ++verdicts;
    if (e.kind == PacketEventKind::kDropped && e.reason.empty()) finding("a drop without a reason");
    if (!std::isfinite(e.age_s)) finding("an event with a non-finite age");
  }
  if (verdicts != 1) finding("not exactly one verdict for one packet: " + std::to_string(verdicts));
  const bool accepted = out.events.front().kind == PacketEventKind::kAccepted;
  if (!accepted) {
    const std::string& reason = out.events.front().reason;
    return reason.substr(0, reason.find(':'));
  }
  {
    const DecodeResult decoded = decodeTrajectory(packet.trajectory);
    if (!decoded.trajectory) finding("accepted a packet that does not decode");
    const DecodedTrajectory& t = *decoded.trajectory;
    for (int k = 0; k <= t.horizonSteps(); ++k) {
      if (!t.sample(t.startTime_s() + k * t.sampleTime_s()).allFinite()) {
        finding("accepted a plan with a non-finite state");
      }
    }
  }
  return "accepted";
}

bool fuzzScenario(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ScenarioSettings settings = parseScenario(text, "fuzz.yaml");
    try {
      validateScenario(settings);
    } catch (const std::exception& error) {
      finding(std::string("parseScenario returned a scenario that does not validate: ") +
              error.what());
    }
    return true;
  } catch (const ScenarioError&) {
    // The contract: a bad file is a ScenarioError naming the key and line.
  } catch (const std::exception& error) {
    finding(std::string("parseScenario threw something other than ScenarioError: ") +
            error.what());
  }
  return false;
}

}  // namespace dnmpc::fuzz
