#include "common/ipopt/ipopt_clock.h"

#include <dlfcn.h>

#include <algorithm>

#include "common/core/cpu_time.h"

namespace dnmpc {
namespace {

struct CoarseCpuClock {
  double cpu_s = -1.0;  // thread CPU time at the last kernel read
  double wall_s = 0.0;  // CLOCK_MONOTONIC at that read
  double returned_s = 0.0;
};

}  // namespace

double ipoptThreadCpuTime_s() {
  thread_local CoarseCpuClock clock;
  const double wall_s = clockSeconds(CLOCK_MONOTONIC);  // vDSO: no system call
  if (clock.cpu_s < 0.0 || wall_s - clock.wall_s >= kIpoptClockResync_s) {
    clock.cpu_s = threadCpuTime_s();
    clock.wall_s = wall_s;
    clock.returned_s = std::max(clock.returned_s, clock.cpu_s);
  } else {
    clock.returned_s = std::max(clock.returned_s, clock.cpu_s + (wall_s - clock.wall_s));
  }
  return clock.returned_s;
}

bool ipoptClockInterposed() {
  // The dynamic linker's global lookup, the one that binds libipopt's PLT entry.
  void* bound = dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv");
  Dl_info where{};
  if (bound == nullptr || dladdr(bound, &where) == 0) return false;
  Dl_info ours{};
  if (dladdr(reinterpret_cast<void*>(&ipoptThreadCpuTime_s), &ours) == 0) return false;
  return where.dli_fbase == ours.dli_fbase;
}

}  // namespace dnmpc
