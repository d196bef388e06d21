// JSON for the benchmarks' machine-readable output: nlohmann's ordered_json (keys in the order
// written, strings escaped by the library) with one rule for numbers JSON cannot hold.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace dnmpc::bench {

using BenchJson = nlohmann::ordered_json;

// JSON has no NaN or infinity: they are written as null, on purpose.
inline BenchJson jsonNumber(double value) {
  return std::isfinite(value) ? BenchJson(value) : BenchJson(nullptr);
}

}  // namespace dnmpc::bench
