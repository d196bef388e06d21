// The clock Ipopt times itself with. Ipopt 3.11 reads the process's CPU time with
// getrusage(RUSAGE_SELF) (Ipopt::CpuTime, and Ipopt::SysTime for its system-time statistic) at
// the start and end of every timed task, a few hundred times per interior-point iteration; on
// these machines one getrusage costs about 3 us, which made it 18 % of an agent's CPU (docs/
// measurements/2026-12-22-solver-cost.md). ipopt_solver.cc defines Ipopt::CpuTime and
// Ipopt::SysTime itself: Debian's
// libipopt calls them through its PLT (objdump: 161 calls of CpuTime@plt), so the definitions
// linked into our programs take the place of the library's (ELF symbol interposition, as a
// malloc replacement does; a libipopt linked with -Bsymbolic would keep its own, only slower).
// Ipopt's clock is then the solving thread's CPU time, not the whole process's (a daemon's DDS
// threads are not the solve), read from the kernel at most every kIpoptClockResync_s and
// advanced by the wall clock in between, so it runs ahead by less than that when the thread is
// preempted. The solve's CPU budget (IpoptSettings::max_cpu_time_s) reads the same clock.
// Ipopt's system-time statistic reads 0 (nothing in dnmpc uses it).
#pragma once

namespace dnmpc {

// The solving thread's CPU time in seconds as Ipopt sees it (non-decreasing per thread).
double ipoptThreadCpuTime_s();
inline constexpr double kIpoptClockResync_s = 5e-4;

// True when libipopt's calls of Ipopt::CpuTime reach ipoptThreadCpuTime_s (the dynamic linker
// resolved the symbol to our definition, not to the library's).
bool ipoptClockInterposed();

}  // namespace dnmpc
