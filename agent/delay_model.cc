#include "agent/delay_model.h"

#include <cmath>
#include <stdexcept>

namespace dnmpc {

std::uint64_t mix64(std::uint64_t value) {
  value += 0x9e3779b97f4a7c15ULL;
  value = (value ^ (value >> 30)) * 0xbf58476d1ce4e5b9ULL;
  value = (value ^ (value >> 27)) * 0x94d049bb133111ebULL;
  return value ^ (value >> 31);
}

DelayModel::DelayModel(const DelaySettings& settings) : settings_(settings) {
  if (!(settings.min_delay_s >= 0.0) || !(settings.max_delay_s >= settings.min_delay_s) ||
      !std::isfinite(settings.max_delay_s)) {
    throw std::invalid_argument("delay: need 0 <= min_delay_s <= max_delay_s (finite)");
  }
  if (!(settings.loss_threshold_s > 0.0)) {
    throw std::invalid_argument("delay.loss_threshold_s: expected > 0");
  }
}

double DelayModel::hopDelay_s(int origin_id, int sender_id, int receiver_id,
                              std::uint64_t sequence) const {
  if (settings_.distribution == DelayDistribution::kNone) return 0.0;
  if (settings_.distribution == DelayDistribution::kFixed) return settings_.max_delay_s;
  std::uint64_t key = mix64(settings_.seed);
  key = mix64(key ^ static_cast<std::uint32_t>(origin_id));
  key = mix64(key ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(sender_id)) << 32));
  key = mix64(key ^ static_cast<std::uint32_t>(receiver_id));
  key = mix64(key ^ sequence);
  const double unit = static_cast<double>(key >> 11) * 0x1.0p-53;  // [0, 1)
  return settings_.min_delay_s + unit * (settings_.max_delay_s - settings_.min_delay_s);
}

}  // namespace dnmpc
