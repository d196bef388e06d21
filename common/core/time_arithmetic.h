// Time stamps from the network are untrusted int64 nanoseconds: differences saturate instead
// of overflowing (a stamp of INT64_MIN once gave an "age" of -9.2e9 s that passed validation).
#pragma once

#include <cstdint>
#include <limits>

namespace dnmpc {

// a - b, clamped to the int64 range.
inline std::int64_t saturatingSub_ns(std::int64_t a, std::int64_t b) {
  std::int64_t out = 0;
  if (!__builtin_sub_overflow(a, b, &out)) return out;
  return b < 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
}

// a + b, clamped to the int64 range.
inline std::int64_t saturatingAdd_ns(std::int64_t a, std::int64_t b) {
  std::int64_t out = 0;
  if (!__builtin_add_overflow(a, b, &out)) return out;
  return b > 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
}

// (a - b) in seconds, saturated.
inline double elapsed_s(std::int64_t a, std::int64_t b) {
  return static_cast<double>(saturatingSub_ns(a, b)) * 1e-9;
}

}  // namespace dnmpc
