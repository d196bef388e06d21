// SIGINT / SIGTERM for the programs (STYLE.md 8): a signal only sets a flag; the program's loop
// polls it and tears down in main.
#pragma once

#include <signal.h>

#include <atomic>

namespace dnmpc {

inline std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" inline void dnmpcOnStopSignal(int /*signal*/) { g_stop_requested.store(true); }

// Routes SIGINT and SIGTERM to g_stop_requested.
inline void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = dnmpcOnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace dnmpc
