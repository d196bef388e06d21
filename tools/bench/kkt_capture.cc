#include "tools/bench/kkt_capture.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "agent/closed_loop.h"
#include "common/ipopt/ma27_compatible.h"
#include "common/linsolve/matrix_market.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc::bench {
namespace {

// The last factorisation of one iteration, copied out of Ipopt's arrays.
struct Factorisation {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> values;
  int negative = 0;
  int zero = 0;
  int in_iteration = 0;  // factorisations Ipopt did in this iteration (inertia corrections)
};

struct Candidate {
  Factorisation matrix;
  double mu = 0.0;
  int iteration = 0;
  int solve_iterations = 0;
  int variables = 0;
  int constraints = 0;
  bool restoration = false;
  long long solve = 0;
  unsigned long long step = 0;
  double after_time_s = 0.0;  // simulated time of the last completed step
  std::string label;
};

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

CLI::App* addKktCaptureCommand(CLI::App* app, KktCaptureOptions* options) {
  CLI::App* command = app->add_subcommand(
      "kkt-capture",
      "write KKT matrices Ipopt factorised with our LDL^T at small mu (Matrix Market, with mu "
      "and the expected inertia) during the in-process closed loop");
  command->add_option("scenario", options->scenario_path, "scenario YAML file")
      ->capture_default_str();
  command->add_option("--out", options->out_dir, "directory for the .mtx files (created)")
      ->required();
  command
      ->add_option("--duration-s", options->duration_s, "simulated time (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--max-mu", options->max_mu,
                   "capture a solve's last iteration with barrier parameter <= this")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command
      ->add_option("--hardest", options->hardest,
                   "matrices from the solves with most iterations, one per step")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  command
      ->add_option("--spread", options->spread,
                   "matrices from the first qualifying solve after each of this many evenly "
                   "spaced times")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  return command;
}

int runKktCapture(const KktCaptureOptions& options, std::ostream& out, std::ostream& err) {
  const ScenarioSettings scenario = loadScenarioFile(options.scenario_path);
  validateScenario(scenario);
  if (options.hardest + options.spread == 0) {
    err << "dnmpc-bench: --hardest 0 and --spread 0 capture nothing\n";
    return 2;
  }
  // Before the run, so that an unusable --out does not cost the whole closed loop.
  std::error_code made;
  std::filesystem::create_directories(options.out_dir, made);
  if (made || !std::filesystem::is_directory(options.out_dir)) {
    err << "dnmpc-bench: cannot create --out " << options.out_dir
        << (made ? ": " + made.message() : std::string()) << "\n";
    return 2;
  }
  const double duration_s = options.duration_s > 0.0 ? options.duration_s : scenario.duration_s;
  std::vector<double> targets;
  for (int i = 0; i < options.spread; ++i) {
    targets.push_back(duration_s * (i + 1) / (options.spread + 1));
  }
  std::vector<std::optional<Candidate>> spread(targets.size());
  std::vector<Candidate> hardest;  // at most options.hardest, distinct steps

  unsigned long long steps_done = 0;
  double last_time_s = 0.0;
  long long solves = 0;
  long long qualifying = 0;
  std::optional<Factorisation> pending;
  int pending_count = 0;
  std::optional<Candidate> best;  // of the current solve
  int solve_iterations = 0;

  auto finishSolve = [&] {
    if (!best) return;
    ++qualifying;
    best->solve_iterations = solve_iterations;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      if (!spread[i] && best->after_time_s >= targets[i]) {
        spread[i] = *best;
        spread[i]->label = "t" + std::to_string(static_cast<int>(targets[i] + 0.5));
        break;
      }
    }
    if (options.hardest > 0) {
      auto same_step = std::find_if(hardest.begin(), hardest.end(),
                                    [&](const Candidate& c) { return c.step == best->step; });
      if (same_step != hardest.end()) {
        if (same_step->solve_iterations < best->solve_iterations) *same_step = *best;
      } else if (static_cast<int>(hardest.size()) < options.hardest) {
        hardest.push_back(*best);
      } else {
        auto easiest = std::min_element(hardest.begin(), hardest.end(),
                                        [](const Candidate& a, const Candidate& b) {
                                          return a.solve_iterations < b.solve_iterations;
                                        });
        if (easiest->solve_iterations < best->solve_iterations) *easiest = *best;
      }
    }
    best.reset();
  };

  const Ma27CompatibleHooksReset reset;  // the observer goes if the run throws
  setKktObserver([&](const KktFactorisation& f) {
    if (!pending) pending.emplace();
    pending->n = f.n;
    pending->irn.assign(f.irn, f.irn + f.nz);
    pending->icn.assign(f.icn, f.icn + f.nz);
    pending->values.assign(f.values, f.values + f.nz);
    pending->negative = f.negative;
    pending->zero = f.zero;
    ++pending_count;
  });

  ClosedLoopOptions loop;
  loop.duration_s = options.duration_s;
  loop.solver.on_iteration = [&](const IpoptIteration& it) {
    if (it.iteration == 0 && !it.restoration) {
      // A new solve; a factorisation before its first step (the multiplier initialisation)
      // belongs to no iteration.
      finishSolve();
      ++solves;
      solve_iterations = 0;
    } else {
      solve_iterations = it.iteration;
      if (pending && it.mu <= options.max_mu) {
        Candidate c;
        c.matrix = std::move(*pending);
        c.matrix.in_iteration = pending_count;
        c.mu = it.mu;
        c.iteration = it.iteration;
        c.variables = it.variables;
        c.constraints = it.constraints;
        c.restoration = it.restoration;
        c.solve = solves;
        c.step = steps_done;
        c.after_time_s = last_time_s;
        best = std::move(c);
      }
    }
    pending.reset();
    pending_count = 0;
  };
  loop.progress = [&](const ClosedLoopProgress& p) {
    steps_done = p.step;
    last_time_s = p.sim_time_s;
    if (p.step % 50 == 0 || p.step == p.steps) {
      err << "\r  t = " << p.sim_time_s << " s  step " << p.step << "/" << p.steps
          << (p.step == p.steps ? "\n" : "") << std::flush;
    }
  };
  const ClosedLoopResult result = runClosedLoop(scenario, loop);
  finishSolve();

  std::vector<Candidate> chosen;
  std::sort(hardest.begin(), hardest.end(), [](const Candidate& a, const Candidate& b) {
    return a.solve_iterations > b.solve_iterations;
  });
  for (std::size_t i = 0; i < hardest.size(); ++i) {
    hardest[i].label = "hard" + std::to_string(i + 1);
    chosen.push_back(hardest[i]);
  }
  for (const auto& s : spread) {
    if (s && std::none_of(chosen.begin(), chosen.end(),
                          [&](const Candidate& c) { return c.solve == s->solve; })) {
      chosen.push_back(*s);
    }
  }
  out << "scenario " << scenario.name << ": " << result.steps << " steps, " << solves
      << " Ipopt solves, " << qualifying << " reached mu <= " << options.max_mu << "\n";
  if (chosen.empty()) {
    err << "dnmpc-bench: no solve reached mu <= " << options.max_mu
        << " with our LDL^T; raise --max-mu\n";
    return 1;
  }
  out << "file                                 n    entries  mu        iter/solve  expected_neg "
         "ldlt_neg ldlt_zero\n";
  for (const Candidate& c : chosen) {
    linsolve::SymmetricMatrixFile file;
    file.info["scenario"] = scenario.name;
    file.info["step"] = std::to_string(c.step);
    file.info["after_sim_time_s"] = number(c.after_time_s);
    file.info["solve"] = std::to_string(c.solve);
    file.info["iteration"] = std::to_string(c.iteration);
    file.info["solve_iterations"] = std::to_string(c.solve_iterations);
    file.info["restoration"] = c.restoration ? "1" : "0";
    file.info["mu"] = number(c.mu);
    file.info["nlp_variables"] = std::to_string(c.variables);
    file.info["nlp_constraints"] = std::to_string(c.constraints);
    file.info["expected_negative_eigenvalues"] = std::to_string(c.constraints);
    file.info["ldlt_negative"] = std::to_string(c.matrix.negative);
    file.info["ldlt_zero"] = std::to_string(c.matrix.zero);
    file.info["factorisations_in_iteration"] = std::to_string(c.matrix.in_iteration);
    if (!linsolve::symmetricFromTriplets(c.matrix.n, static_cast<int>(c.matrix.irn.size()),
                                         c.matrix.irn.data(), c.matrix.icn.data(),
                                         c.matrix.values.data(), 1, &file)) {
      err << "dnmpc-bench: a captured matrix has an index out of range\n";
      return 1;
    }
    const std::string name = "kkt_" + c.label + "_step" + std::to_string(c.step) + ".mtx";
    const std::filesystem::path path = std::filesystem::path(options.out_dir) / name;
    std::ofstream stream(path);
    linsolve::writeMatrixMarket(file, stream);
    if (!stream) {
      err << "dnmpc-bench: cannot write " << path.string() << "\n";
      return 1;
    }
    char line[256];
    std::snprintf(line, sizeof line, "%-34s %5d %8zu  %.2e  %3d/%-3d     %5d       %5d    %d\n",
                  name.c_str(), file.n, file.values.size(), c.mu, c.iteration, c.solve_iterations,
                  c.constraints, c.matrix.negative, c.matrix.zero);
    out << line;
  }
  return 0;
}

}  // namespace dnmpc::bench
