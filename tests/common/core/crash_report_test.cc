#include "common/core/crash_report.h"

#include <gtest/gtest.h>
#include <signal.h>

namespace dnmpc {
namespace {

// The process dies of the signal it got (a launcher still sees "killed by signal 11"), after
// writing the program's name, the signal and a backtrace to stderr.
TEST(CrashReportDeathTest, AFatalSignalPrintsABacktraceAndStillKillsTheProcess) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        installCrashReporter("dnmpc-test");
        raise(SIGSEGV);
      },
      testing::KilledBySignal(SIGSEGV), "dnmpc-test: fatal signal 11\nbacktrace \\(innermost first\\):\n");
  EXPECT_EXIT(
      {
        installCrashReporter("dnmpc-test");
        abort();
      },
      testing::KilledBySignal(SIGABRT), "dnmpc-test: fatal signal 6\n");
}

// The frames name functions of the executable (it exports its symbols).
TEST(CrashReportDeathTest, TheBacktraceNamesTheFrames) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        installCrashReporter("dnmpc-test");
        raise(SIGBUS);
      },
      testing::KilledBySignal(SIGBUS), "dnmpcOnFatalSignal");
}

}  // namespace
}  // namespace dnmpc
