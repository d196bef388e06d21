// dds_intruder: the hostile test's outsider (plain_dds_intruder.h) as a program, for
// stress_starts.sh: joins a run's domain and partition after --join-after-ms, announces the
// plan and tick types, and for --seconds copies every genuine plan it reads into a forgery
// (high sequence, the leader 400 m away) and writes clock ticks far ahead; then leaves.
//   dds_intruder --domain D --partition P [--join-after-ms M] [--seconds S]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "tests/tools/launch/plain_dds_intruder.h"

int main(int argc, char** argv) {
  CLI::App app{"dds_intruder: an outsider on a run's domain (plain Fast DDS, loopback only)"};
  int domain = 0;
  std::string partition;
  int join_after_ms = 0;
  double seconds = 1.0;
  app.add_option("--domain", domain, "DDS domain")->required()->check(CLI::Range(0, 232));
  app.add_option("--partition", partition, "the run's partition")->required();
  app.add_option("--join-after-ms", join_after_ms, "wait before joining")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seconds", seconds, "how long to stay")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  std::this_thread::sleep_for(std::chrono::milliseconds(join_after_ms));
  dnmpc::testing::PlainDdsIntruder intruder(domain, partition);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int written = 0;
  std::uint64_t round = 0;
  while (std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ++round;
    for (int origin = 1; origin <= 5; ++origin) {
      if (auto plan = intruder.newestDirectPlan(origin)) {
        plan->sequence_number(1'000'000 * round + plan->sequence_number());
        if (!plan->payload().empty()) plan->payload().back() += 400.0f;
        written += intruder.writePlan(*plan) ? 1 : 0;
      }
    }
    dnmpc_idl::ClockTick ahead;
    ahead.step(100'000 + round);
    intruder.writeTick(ahead);
  }
  std::printf("dds_intruder: %d forged plans written in %.1f s\n", written, seconds);
  return 0;
}
