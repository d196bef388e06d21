// libFuzzer entry point for one target of fuzz_targets.h, chosen at build time
// (DNMPC_FUZZ_TARGET = fuzz_packet | fuzz_scenario). Built only with -DDNMPC_LIBFUZZER=ON.
#include <cstddef>
#include <cstdint>

#include "tools/fuzz/fuzz_targets.h"

#define DNMPC_FUZZ_CALL_(name) dnmpc::fuzz::name
#define DNMPC_FUZZ_CALL(name) DNMPC_FUZZ_CALL_(name)

namespace dnmpc::fuzz {
inline void fuzz_packet(const std::uint8_t* data, std::size_t size) { fuzzPacket(data, size); }
inline void fuzz_scenario(const std::uint8_t* data, std::size_t size) { fuzzScenario(data, size); }
}  // namespace dnmpc::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  DNMPC_FUZZ_CALL(DNMPC_FUZZ_TARGET)(data, size);
  return 0;
}
