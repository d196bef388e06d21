#include "tools/bench/ldlt_order_benchmark.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "agent/closed_loop.h"
#include "common/analysis/run_data.h"
#include "common/analysis/run_metrics.h"
#include "common/ipopt/ma27_compatible.h"
#include "common/linsolve/matrix_market.h"
#include "common/linsolve/sparse_ldlt.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

// Rows with a zero diagonal (absent or stored as 0), as ma27_compatible delays them.
std::vector<char> zeroDiagonalRows(const linsolve::SymmetricMatrixFile& m) {
  std::vector<char> delayed(static_cast<std::size_t>(m.n), 1);
  std::vector<double> diagonal(static_cast<std::size_t>(m.n), 0.0);
  for (std::size_t e = 0; e < m.values.size(); ++e) {
    if (m.rows[e] == m.cols[e]) diagonal[m.rows[e]] += m.values[e];
  }
  for (int i = 0; i < m.n; ++i) delayed[i] = diagonal[i] == 0.0;
  return delayed;
}

int matrixBenchmark(const LdltOrderBenchmarkOptions& options, std::ostream& out,
                    std::ostream& err) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(options.kkt_dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(options.kkt_dir)) {
      if (entry.path().extension() == ".mtx") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    err << "dnmpc-bench: no .mtx files in " << options.kkt_dir << "\n";
    return 1;
  }
  out << "matrix                          n order  order_ms   nnz(L)     flops  fact+solve_us "
         "(median, min)  neg zero delayed_bad  rel_residual\n";
  for (const auto& path : files) {
    std::ifstream stream(path);
    linsolve::SymmetricMatrixFile m;
    std::string error;
    if (!linsolve::readMatrixMarket(stream, &m, &error)) {
      err << "dnmpc-bench: " << path.string() << ": " << error << "\n";
      return 1;
    }
    const std::vector<char> delayed = zeroDiagonalRows(m);
    std::mt19937 random(12345);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::vector<double> b(static_cast<std::size_t>(m.n));
    for (double& v : b) v = uniform(random);
    for (const std::string& name : options.orders) {
      linsolve::Ordering ordering{};
      if (!linsolve::parseOrdering(name.c_str(), &ordering)) continue;
      linsolve::SymmetricGraph graph;
      linsolve::buildGraph(m.n, static_cast<int>(m.rows.size()), m.rows.data(), m.cols.data(), 0,
                           &graph);
      std::vector<double> order_s;
      std::vector<int> order;
      for (int r = 0; r < std::max(1, options.repeat / 20); ++r) {
        const auto start = Clock::now();
        order = linsolve::eliminationOrder(graph, delayed, ordering);
        order_s.push_back(seconds(start));
      }
      const int bad = linsolve::delayedNodesWithoutAnEarlierNeighbour(graph, delayed, order);
      linsolve::SparseLdlt ldlt;
      if (!ldlt.analyse(m.n, m.rows, m.cols, delayed, ordering)) {
        err << "dnmpc-bench: " << path.string() << ": analysis failed\n";
        return 1;
      }
      linsolve::SymbolicFactor symbolic;
      linsolve::analyseSymbolic(m.n, static_cast<int>(m.rows.size()), m.rows.data(), m.cols.data(),
                                0, ldlt.order(), &symbolic);
      double flops = 0.0;
      for (int k = 0; k < m.n; ++k) {
        const double c = symbolic.lp[k + 1] - symbolic.lp[k];
        flops += c * c;
      }
      std::vector<double> times;
      linsolve::Inertia inertia;
      std::vector<double> x;
      for (int r = 0; r < options.repeat; ++r) {
        const auto start = Clock::now();
        inertia = ldlt.factorize(m.values);
        x = ldlt.solve(b);
        times.push_back(seconds(start));
      }
      // ||b - A x||_inf / (||A||_inf ||x||_inf + ||b||_inf)
      std::vector<double> r = b, row_abs(static_cast<std::size_t>(m.n), 0.0);
      for (std::size_t e = 0; e < m.values.size(); ++e) {
        const int i = m.rows[e], j = m.cols[e];
        r[i] -= m.values[e] * x[j];
        row_abs[i] += std::abs(m.values[e]);
        if (i != j) {
          r[j] -= m.values[e] * x[i];
          row_abs[j] += std::abs(m.values[e]);
        }
      }
      double r_max = 0.0, x_max = 0.0, b_max = 0.0, a_max = 0.0;
      for (int i = 0; i < m.n; ++i) {
        r_max = std::max(r_max, std::abs(r[i]));
        x_max = std::max(x_max, std::abs(x[i]));
        b_max = std::max(b_max, std::abs(b[i]));
        a_max = std::max(a_max, row_abs[i]);
      }
      char line[256];
      std::snprintf(line, sizeof line,
                    "%-28s %5d %-4s %8.3f %8lld %9.3g   %8.1f %8.1f      %4d %4d %6d     %9.2e\n",
                    path.filename().string().c_str(), m.n, name.c_str(), 1e3 * median(order_s),
                    static_cast<long long>(ldlt.factorNonzeros()), flops, 1e6 * median(times),
                    1e6 * *std::min_element(times.begin(), times.end()), inertia.negative,
                    inertia.zero, bad, r_max / (a_max * x_max + b_max));
      out << line;
    }
  }
  return 0;
}

double processCpuTime_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

int closedLoopBenchmark(const LdltOrderBenchmarkOptions& options, std::ostream& out,
                        std::ostream& err) {
  const ScenarioSettings scenario = loadScenarioFile(options.scenario_path);
  validateScenario(scenario);
  out << "order  cpu_s/sim_s  process  solve_ms_p50  p95    p99    max     iter_mean  fallbacks "
         "retries  min_sep_m  formation_rms_m  formation_max_m\n";
  for (const std::string& name : options.orders) {
    linsolve::Ordering ordering{};
    if (!linsolve::parseOrdering(name.c_str(), &ordering)) {
      err << "dnmpc-bench: unknown order " << name << " (md or amd)\n";
      return 2;
    }
    const Ma27CompatibleHooksReset reset;  // md again after this order's run, or if it throws
    setMa27CompatibleOrdering(ordering);
    ClosedLoopOptions loop;
    loop.duration_s = options.duration_s;
    const double cpu_start = processCpuTime_s();
    const ClosedLoopResult result = runClosedLoop(scenario, loop);
    const double process_cpu_s = processCpuTime_s() - cpu_start;
    std::vector<double> solve_ms;
    double step_cpu_s = 0.0, iterations = 0.0;
    for (const AgentStepReport& r : result.reports) {
      solve_ms.push_back(r.solve_time_s * 1e3);
      step_cpu_s += r.step_cpu_time_s;
      iterations += r.iterations;
    }
    RunData run;
    run.steps = result.reports;
    const RunMetrics metrics = analyseRun(scenario, run).metrics;
    const double sim_s = result.sim_duration_s;
    char line[320];
    std::snprintf(line, sizeof line,
                  "%-5s  %10.3f  %7.3f  %11.2f  %6.2f %6.2f %7.2f   %8.2f  %9d %7d  %9.3f  %15.4f  "
                  "%15.4f\n",
                  name.c_str(), step_cpu_s / sim_s, process_cpu_s / sim_s, quantile(solve_ms, 0.5),
                  quantile(solve_ms, 0.95), quantile(solve_ms, 0.99), quantile(solve_ms, 1.0),
                  iterations / static_cast<double>(std::max<std::size_t>(1, solve_ms.size())),
                  metrics.solver_fallbacks, metrics.solver_retries, metrics.min_separation_m,
                  metrics.formation_error_rms_m, metrics.formation_error_max_m);
    out << line << std::flush;
  }
  return 0;
}

}  // namespace

CLI::App* addLdltOrderBenchmarkCommand(CLI::App* app, LdltOrderBenchmarkOptions* options) {
  CLI::App* command = app->add_subcommand(
      "ldlt-order",
      "compare the LDL^T elimination orders (md: hand-written minimum degree, amd: SuiteSparse "
      "AMD + delayed-row fix-up) on KKT matrices or in the closed loop");
  command->add_option("--kkt-dir", options->kkt_dir, "directory of .mtx KKT matrices")
      ->capture_default_str();
  command->add_option("--repeat", options->repeat, "factorise + solve repetitions per matrix")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--order", options->orders, "orders to compare, in this order (md, amd)")
      ->check(CLI::IsMember({"md", "amd"}));
  command->add_flag("--closed-loop", options->closed_loop,
                    "run the in-process closed loop of --scenario once per order instead");
  command->add_option("--scenario", options->scenario_path, "scenario YAML (with --closed-loop)")
      ->capture_default_str();
  command
      ->add_option("--duration-s", options->duration_s,
                   "simulated time (with --closed-loop; default: the scenario's)")
      ->check(CLI::PositiveNumber);
  return command;
}

int runLdltOrderBenchmark(const LdltOrderBenchmarkOptions& options, std::ostream& out,
                          std::ostream& err) {
  return options.closed_loop ? closedLoopBenchmark(options, out, err)
                             : matrixBenchmark(options, out, err);
}

}  // namespace dnmpc::bench
