// `dnmpc-bench codec`: every codec over synthetic plan families and recorded closed-loop plans;
// prints a table and a JSON object with sizes, compression factors, fit times and errors.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "common/settings/scenario_settings.h"

namespace CLI {
class App;
}

namespace dnmpc::bench {

struct CodecBenchmarkOptions {
  int count = 200;              // plans per synthetic family
  std::uint64_t seed = 1;       // of the synthetic plans
  std::string json_path;        // also write the JSON object here (empty: stdout only)
  std::string plans_directory;  // RUN_DIR holding plans.csv (empty: synthetic only)
  double sample_time_s = 0.1;   // T of the recorded plans (the CSV does not carry it)
  bool synthetic = true;        // run the synthetic families
  // nn, chebyshev, raw; nn-cold is the network without warm start, for comparison.
  std::vector<std::string> codecs = {"nn", "chebyshev", "raw"};
  CodecSettings codec;  // network size, iterations, Chebyshev coefficients
};

// Adds the `codec` subcommand with its options to app; parsed values land in *options, which
// must outlive parsing.
CLI::App* addCodecBenchmarkCommand(CLI::App* app, CodecBenchmarkOptions* options);

// Runs the benchmark: table then JSON on out, progress and errors on err. Returns the process
// exit code (0, or 1 for bad input such as a malformed plans.csv).
int runCodecBenchmark(const CodecBenchmarkOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dnmpc::bench
