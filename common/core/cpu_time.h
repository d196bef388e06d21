// The calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID): what a step, a fit or a solve used of
// the processor, whatever else the process's threads did meanwhile; and the process's.
#pragma once

#include <time.h>

namespace dnmpc {

inline double clockSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double threadCpuTime_s() { return clockSeconds(CLOCK_THREAD_CPUTIME_ID); }

// The whole process's CPU time (CLOCK_PROCESS_CPUTIME_ID): every thread, user and system.
inline double processCpuTime_s() { return clockSeconds(CLOCK_PROCESS_CPUTIME_ID); }

}  // namespace dnmpc
