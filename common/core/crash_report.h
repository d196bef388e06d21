// A fatal signal (segmentation fault, bus error, abort, ...) prints the program's name, the
// signal and a backtrace to stderr before the process dies with the same signal, so that a
// crash in a daemon started by dnmpc-launch leaves its cause in the agent's log (the launcher
// prints the log's last lines). The addresses resolve with
//   addr2line -f -C -e build/bin/dnmpc-agent 0xOFFSET
// (the executables export their symbols, so most frames already carry a function name).
#pragma once

#include <execinfo.h>
#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <initializer_list>

namespace dnmpc {

inline const char* g_crash_program_name = "dnmpc";

extern "C" inline void dnmpcOnFatalSignal(int signal_number) {
  // Only async-signal-safe calls: write(2) and backtrace_symbols_fd (backtrace's first call
  // may allocate; installCrashReporter calls it once beforehand).
  const char* name = g_crash_program_name;
  (void)!write(STDERR_FILENO, name, strlen(name));
  const char* what = ": fatal signal ";
  (void)!write(STDERR_FILENO, what, strlen(what));
  char digits[4] = {static_cast<char>('0' + signal_number / 10 % 10),
                    static_cast<char>('0' + signal_number % 10), '\n', '\0'};
  (void)!write(STDERR_FILENO, signal_number >= 10 ? digits : digits + 1,
               signal_number >= 10 ? 3 : 2);
  const char* header = "backtrace (innermost first):\n";
  (void)!write(STDERR_FILENO, header, strlen(header));
  void* frames[64];
  const int count = backtrace(frames, 64);
  backtrace_symbols_fd(frames, count, STDERR_FILENO);
  // Die of the same signal (the handler was installed with SA_RESETHAND).
  raise(signal_number);
}

// Installs the handler for SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT on an alternate stack
// (a stack overflow must still be reported).
inline void installCrashReporter(const char* program_name) {
  g_crash_program_name = program_name;
  void* warm[1];
  backtrace(warm, 1);  // loads libgcc's unwinder now, not inside the handler
  static char alternate_stack[64 * 1024];
  stack_t stack{};
  stack.ss_sp = alternate_stack;
  stack.ss_size = sizeof(alternate_stack);
  sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_handler = dnmpcOnFatalSignal;
  action.sa_flags = SA_RESETHAND | SA_ONSTACK;
  sigemptyset(&action.sa_mask);
  for (int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
    sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace dnmpc
