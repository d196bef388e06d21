// Hot paths allocate nothing in steady state: sampling and resampling run in the MPC tick, and
// the network's LM loop runs on every plan. Counts heap allocations with a replaced operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "common/codec/codec.h"
#include "common/settings/setting_names.h"
#include "tests/common/codec/test_plans.h"

namespace {
std::atomic<long> allocation_count{0};
}

void* operator new(std::size_t size) {
  allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (void* pointer = std::malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }

namespace dnmpc {
namespace {

using testing::makePlan;
using testing::PlanShape;

long allocationsDuring(const std::function<void()>& work) {
  const long before = allocation_count.load();
  work();
  return allocation_count.load() - before;
}

TEST(CodecAllocationTest, SamplingAndResamplingAllocateNothing) {
  for (const CodecKind kind : {CodecKind::kNeuralNetwork, CodecKind::kChebyshev, CodecKind::kRaw}) {
    CodecSettings settings;
    settings.kind = kind;
    const DecodeResult decoded =
        decodeTrajectory(makeEncoder(settings)->encode(makePlan(PlanShape::kTurning)));
    ASSERT_TRUE(decoded.trajectory.has_value());
    const DecodedTrajectory& trajectory = *decoded.trajectory;
    StateSamples out(kStateSize, 51);
    double sink = 0.0;
    const std::function<void()> work = [&] {
      for (double t = -1.0; t < 7.0; t += 0.013)
        sink += trajectory.sample(trajectory.startTime_s() + t)(kX);
      resample(trajectory, trajectory.startTime_s() + 0.3, 0.1, 50, &out);
    };
    EXPECT_EQ(allocationsDuring(work), 0) << settingName(kind);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(CodecAllocationTest, NetworkFitAllocationsDoNotGrowWithIterations) {
  // The packet's vectors and the self-check decode allocate a fixed number of times; the LM
  // iterations must add nothing.
  long counts[2] = {0, 0};
  int iterations[2] = {0, 0};
  const int budgets[2] = {3, 60};
  for (int run = 0; run < 2; ++run) {
    NeuralNetworkEncoderOptions options;
    options.max_iterations = budgets[run];
    options.fallback_position_rms_m = std::numeric_limits<double>::infinity();
    NeuralNetworkEncoder encoder(options);
    encoder.encode(makePlan(PlanShape::kTurning, 0));  // sizes the workspace
    EncodeStats stats;
    counts[run] =
        allocationsDuring([&] { encoder.encode(makePlan(PlanShape::kTurning, 0), &stats); });
    iterations[run] = stats.iterations;
    // makePlan itself allocates; measure it alone and subtract.
    counts[run] -= allocationsDuring([&] { const auto plan = makePlan(PlanShape::kTurning, 0); });
  }
  EXPECT_EQ(counts[0], counts[1]) << "iterations " << iterations[0] << " vs " << iterations[1];
  EXPECT_LE(counts[0], 20);
}

}  // namespace
}  // namespace dnmpc
