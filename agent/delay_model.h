// The paper's random network delay, simulated by the application (the kernel here has no
// netem). A hop's delay is drawn from a counter-based generator keyed by (seed, origin, sender,
// receiver, sequence), so it does not depend on when or in which order packets are handled:
// two lockstep runs of a scenario draw exactly the same delays, in one process or in many.
#pragma once

#include <cstdint>

#include "common/settings/scenario_settings.h"

namespace dnmpc {

// SplitMix64 finaliser: a bijective 64-bit mixer (Steele, Lea, Flood 2014).
std::uint64_t mix64(std::uint64_t value);

class DelayModel {
 public:
  // Throws std::invalid_argument for inconsistent bounds.
  explicit DelayModel(const DelaySettings& settings);

  // Delay of one hop of packet (origin, sequence) from sender to receiver.
  double hopDelay_s(int origin_id, int sender_id, int receiver_id, std::uint64_t sequence) const;
  double lossThreshold_s() const { return settings_.loss_threshold_s; }
  const DelaySettings& settings() const { return settings_; }

 private:
  DelaySettings settings_;
};

}  // namespace dnmpc
