// The term list's evaluation callbacks allocate nothing in steady state (DESIGN.md: the NLP's
// callbacks run every interior-point iteration). Counts every malloc of the process, Eigen's
// included, by interposing malloc over glibc's.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <memory>

#include "common/nmpc/terms/bounds_terms.h"
#include "common/nmpc/terms/dynamics_term.h"
#include "common/nmpc/terms/separation_term.h"
#include "common/nmpc/terms/term_program.h"
#include "common/nmpc/terms/tracking_terms.h"
#include "common/vehicle/vehicle_registry.h"

namespace {
std::atomic<long> malloc_count{0};
}

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  malloc_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

namespace dnmpc {
namespace {

// The counter sees Eigen's heap allocations (which bypass operator new).
TEST(TermAllocationCounter, CountsAnEigenAllocation) {
  const long before = malloc_count.load();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(100);
  EXPECT_GT(malloc_count.load() - before, 0);
  EXPECT_EQ(v.sum(), 0.0);
}

class TermAllocation : public ::testing::TestWithParam<std::string> {};

TEST_P(TermAllocation, CallbacksAllocateNothingAfterTheFirstRound) {
  const auto vehicle = makeVehicle(GetParam(), {}, 0.1);
  const int nx = vehicle->stateSize();
  const int nu = vehicle->inputSize();
  const int d = vehicle->positionDimension();
  const int n = 10;
  const StageLayout layout(nx, nu, n);
  DynamicsTerm dynamics(*vehicle, layout);
  StateTrackingTerm tracking("tracking", layout, 1, n - 1, Eigen::MatrixXd::Identity(nx, nx));
  StateTrackingTerm terminal("terminal", layout, n, n, Eigen::MatrixXd::Identity(nx, nx));
  InputTrackingTerm inputs(layout, Eigen::MatrixXd::Identity(nu, nu));
  BoxBoundsTerm boxes(*vehicle, layout);
  PathConstraintTerm path(*vehicle, layout);
  SeparationTerm separation(layout, vehicle->description().position_indices, 10.0, 2.0);
  HalfSpaces h{Eigen::MatrixXd::Zero(d, n + 1), Eigen::VectorXd::Constant(n + 1, -1.0)};
  h.normals.row(0).setOnes();
  separation.setConstraints({h, h});
  TermProgram program(layout);
  program.setTerms({&dynamics, &tracking, &terminal, &inputs, &boxes, &path, &separation});
  program.setStart(Eigen::VectorXd::Constant(nx, 0.1),
                   Eigen::VectorXd::LinSpaced(layout.stageVariables(), -0.5, 0.5));
  const NlpDimensions dims = program.dimensions();
  Eigen::VectorXd z(dims.variables), gradient(dims.variables), g(dims.constraints);
  Eigen::VectorXd jacobian(dims.jacobian_nonzeros), hessian(dims.hessian_nonzeros);
  const Eigen::VectorXd multipliers = Eigen::VectorXd::Constant(dims.constraints, 0.3);
  program.startingPoint(z);
  const auto round = [&] {
    double f = program.objective(z);
    program.objectiveGradient(z, gradient);
    program.constraints(z, g);
    program.jacobianValues(z, jacobian);
    program.hessianValues(z, 0.7, multipliers, hessian);
    return f;
  };
  round();  // scratch sized here
  const long before = malloc_count.load();
  const double f = round();
  EXPECT_EQ(malloc_count.load() - before, 0);
  EXPECT_TRUE(std::isfinite(f));
}

std::vector<std::string> registeredNames() {
  std::vector<std::string> names;
  for (const VehicleModelEntry& e : vehicleModels()) names.push_back(e.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(EveryModel, TermAllocation, ::testing::ValuesIn(registeredNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace dnmpc
