// The fuzz targets (tools/fuzz/fuzz_targets.h) on seeded mutations of genuine inputs: a packet
// as agent 2 of paper_weak receives it, and the shipped scenario files. A violated contract
// aborts the process (the test then fails with the target's message on stderr); every input of
// a run is reproducible from its seed. DNMPC_FUZZ_RUNS=N runs N inputs per target (default
// 3000 packets, each on a fresh agent (3.6 ms), and 2000 scenarios); tools/fuzz.sh runs libFuzzer
// for longer.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tools/fuzz/fuzz_targets.h"

namespace dnmpc::fuzz {
namespace {

int runs(int fallback) {
  const char* text = std::getenv("DNMPC_FUZZ_RUNS");
  return text != nullptr ? std::max(1, std::atoi(text)) : fallback;
}

std::string sourceFile(const std::string& path) {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  std::ifstream in(std::string(root != nullptr ? root : ".") + "/" + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Byte-level mutations, as libFuzzer's default mutators do them: bit flips, interesting values
// (0, -1, extremes, NaN and infinity as float and double bytes), erased, duplicated and
// truncated spans.
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : engine_(seed) {}

  std::vector<std::uint8_t> mutate(std::vector<std::uint8_t> bytes) {
    const int edits = 1 + static_cast<int>(below(4));
    for (int e = 0; e < edits; ++e) {
      if (bytes.empty()) bytes.push_back(0);
      const std::size_t at = below(bytes.size());
      switch (below(6)) {
        case 0:
          bytes[at] ^= static_cast<std::uint8_t>(1u << below(8));
          break;
        case 1:
          bytes[at] = static_cast<std::uint8_t>(below(256));
          break;
        case 2: {
          const std::vector<std::uint8_t> value = interesting();
          for (std::size_t i = 0; i < value.size() && at + i < bytes.size(); ++i) bytes[at + i] = value[i];
          break;
        }
        case 3:
          bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                      bytes.begin() + static_cast<std::ptrdiff_t>(std::min(bytes.size(), at + 1 + below(16))));
          break;
        case 4: {
          const std::size_t length = std::min(bytes.size() - at, 1 + below(32));
          std::vector<std::uint8_t> span(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                                         bytes.begin() + static_cast<std::ptrdiff_t>(at + length));
          bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(below(bytes.size())), span.begin(),
                       span.end());
          break;
        }
        default:
          bytes.resize(below(bytes.size() + 1));
          break;
      }
    }
    return bytes;
  }

 private:
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(engine_() % n); }

  template <typename T>
  static std::vector<std::uint8_t> bytesOf(T value) {
    std::vector<std::uint8_t> out(sizeof(T));
    std::memcpy(out.data(), &value, sizeof(T));
    return out;
  }

  std::vector<std::uint8_t> interesting() {
    switch (below(10)) {
      case 0: return bytesOf<std::int64_t>(std::numeric_limits<std::int64_t>::min());
      case 1: return bytesOf<std::int64_t>(std::numeric_limits<std::int64_t>::max());
      case 2: return bytesOf<std::int32_t>(-1);
      case 3: return bytesOf<std::int32_t>(0);
      case 4: return bytesOf<float>(std::numeric_limits<float>::quiet_NaN());
      case 5: return bytesOf<float>(std::numeric_limits<float>::infinity());
      case 6: return bytesOf<float>(3e38f);
      case 7: return bytesOf<double>(std::numeric_limits<double>::quiet_NaN());
      case 8: return bytesOf<double>(1e-300);
      default: return bytesOf<std::uint16_t>(0xffff);
    }
  }

  std::mt19937_64 engine_;
};

TEST(FuzzTargetsTest, PacketsAreAcceptedOrDroppedWithAReasonNeverCrash) {
  const std::vector<std::uint8_t> genuine = genuinePacketBytes();
  EXPECT_EQ(fuzzPacket(genuine.data(), genuine.size()), "accepted") << "the seed itself";
  Mutator mutator(20261216);
  std::vector<std::uint8_t> input = genuine;
  const int count = runs(3000);
  std::map<std::string, int> verdicts;
  for (int i = 0; i < count; ++i) {
    // Mostly one or a few edits away from a genuine packet, sometimes a chain of them.
    input = (i % 4 == 0) ? genuine : input;
    input = mutator.mutate(input);
    ++verdicts[fuzzPacket(input.data(), input.size())];
  }
  // The mutations reach the decoder and the plausibility checks, not only the header checks.
  EXPECT_GT(verdicts["accepted"], 0);
  EXPECT_GT(verdicts["malformed"], 0);
  EXPECT_GT(verdicts["implausible"], 0);
  for (const auto& [verdict, n] : verdicts) RecordProperty("packets_" + verdict, std::to_string(n));
}

TEST(FuzzTargetsTest, ScenarioFilesLoadOrFailWithAScenarioError) {
  std::vector<std::string> seeds;
  for (const char* path : {"scenarios/paper_weak.yaml", "scenarios/crossing.yaml"}) {
    seeds.push_back(sourceFile(path));
    ASSERT_GT(seeds.back().size(), 100u) << path;
  }
  Mutator mutator(7);
  const int count = runs(2000);
  int loaded = 0;
  for (int i = 0; i < count; ++i) {
    const std::string& seed = seeds[static_cast<std::size_t>(i) % seeds.size()];
    std::vector<std::uint8_t> bytes = mutator.mutate(std::vector<std::uint8_t>(seed.begin(), seed.end()));
    loaded += fuzzScenario(bytes.data(), bytes.size()) ? 1 : 0;
  }
  // Both outcomes occur: edits in comments still load, most others are refused.
  EXPECT_GT(loaded, 0);
  EXPECT_LT(loaded, count);
  RecordProperty("scenario_inputs", std::to_string(count));
  RecordProperty("scenario_loaded", std::to_string(loaded));
}

}  // namespace
}  // namespace dnmpc::fuzz
