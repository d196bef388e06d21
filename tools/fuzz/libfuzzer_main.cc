// libFuzzer entry point for one target of fuzz_targets.h, chosen at build time
// (DNMPC_FUZZ_TARGET = fuzz_packet | fuzz_scenario). Built only with -DDNMPC_LIBFUZZER=ON.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "tools/fuzz/fuzz_targets.h"

#define DNMPC_FUZZ_CALL_(name) dnmpc::fuzz::name
#define DNMPC_FUZZ_CALL(name) DNMPC_FUZZ_CALL_(name)

namespace dnmpc::fuzz {
inline void fuzz_packet(const std::uint8_t* data, std::size_t size) { fuzzPacket(data, size); }
inline void fuzz_scenario(const std::uint8_t* data, std::size_t size) { fuzzScenario(data, size); }
}  // namespace dnmpc::fuzz

// With DNMPC_FUZZ_SEED_DIR set, the packet target first writes a genuine packet's bytes there
// (tools/fuzz.sh seeds its corpus with it: mutations of a plan that is accepted reach the
// decoding and plausibility checks that random bytes rarely get past).
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const char* dir = std::getenv("DNMPC_FUZZ_SEED_DIR");
  if (dir != nullptr && std::string(DNMPC_FUZZ_TARGET_NAME) == "fuzz_packet") {
    const std::vector<std::uint8_t> bytes = dnmpc::fuzz::genuinePacketBytes();
    std::ofstream(std::string(dir) + "/genuine_packet", std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  DNMPC_FUZZ_CALL(DNMPC_FUZZ_TARGET)(data, size);
  return 0;
}
