#include "tools/bench/collision_benchmark.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "agent/closed_loop.h"
#include "common/analysis/run_grid.h"
#include "common/analysis/run_metrics.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "common/settings/setting_names.h"
#include "tools/bench/bench_json.h"
#include "tools/scenario/scenario_generator.h"

namespace dnmpc::bench {
namespace {

using json = BenchJson;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// One closed loop of the benchmark and what came of it.
struct CollisionRun {
  int index = 0;  // position in the run list (workers take every J-th)
  int agents = 0;
  double radius_m = 0.0;
  std::string mode;
  std::uint64_t seed = 0;
  ScenarioSettings scenario;  // not sent back by workers
  std::string scenario_name;
  double duration_s = 0.0;
  bool done = false;  // scored (a run that failed or whose worker died is not)
  CollisionRunScore score;
  double wall_time_s = 0.0;
};

// JSON has no NaN: null both ways.
json number(double value) { return jsonNumber(value); }
double numberFrom(const json& value) { return value.is_null() ? kNan : value.get<double>(); }

json numbers(const std::vector<double>& values) {
  json array = json::array();
  for (double v : values) array.push_back(number(v));
  return array;
}

std::vector<double> numbersFrom(const json& array) {
  std::vector<double> values;
  for (const json& v : array) values.push_back(numberFrom(v));
  return values;
}

json runToJson(const CollisionRun& run) {
  const CollisionRunScore& s = run.score;
  return {{"index", run.index},
          {"agents", run.agents},
          {"radius_m", run.radius_m},
          {"mode", run.mode},
          {"seed", run.seed},
          {"scenario", run.scenario_name},
          {"duration_s", run.duration_s},
          {"safety_radius_m", s.safety_radius_m},
          {"min_separation_m", number(s.min_separation_m)},
          {"min_separation_pair", {s.min_separation_pair[0], s.min_separation_pair[1]}},
          {"min_separation_time_s", number(s.min_separation_time_s)},
          {"separated", s.separated},
          {"deep_intrusion", s.deep_intrusion},
          {"scored_agents", s.scored_agents},
          {"straight_line_time_s", numbers(s.straight_line_time_s)},
          {"goal_time_s", numbers(s.goal_time_s)},
          {"at_goal_at_end", s.at_goal_at_end},
          {"never_reached", s.never_reached},
          {"goal_time_ratio_mean", number(s.goal_time_ratio_mean)},
          {"success", s.success},
          {"solves", s.solves},
          {"fallbacks", s.fallbacks},
          {"step_cpu_s", s.step_cpu_s},
          {"sim_duration_s", s.sim_duration_s},
          {"cpu_s_per_sim_s", number(s.step_cpu_s / s.sim_duration_s)},
          {"wall_time_s", run.wall_time_s}};
}

CollisionRun runFromJson(const json& row) {
  CollisionRun run;
  run.index = row.at("index").get<int>();
  run.agents = row.at("agents").get<int>();
  run.radius_m = row.at("radius_m").get<double>();
  run.mode = row.at("mode").get<std::string>();
  run.seed = row.at("seed").get<std::uint64_t>();
  run.scenario_name = row.at("scenario").get<std::string>();
  run.duration_s = row.at("duration_s").get<double>();
  run.wall_time_s = row.at("wall_time_s").get<double>();
  CollisionRunScore& s = run.score;
  s.safety_radius_m = row.at("safety_radius_m").get<double>();
  s.min_separation_m = numberFrom(row.at("min_separation_m"));
  s.min_separation_pair[0] = row.at("min_separation_pair").at(0).get<int>();
  s.min_separation_pair[1] = row.at("min_separation_pair").at(1).get<int>();
  s.min_separation_time_s = numberFrom(row.at("min_separation_time_s"));
  s.separated = row.at("separated").get<bool>();
  s.deep_intrusion = row.at("deep_intrusion").get<bool>();
  s.scored_agents = row.at("scored_agents").get<std::vector<int>>();
  s.straight_line_time_s = numbersFrom(row.at("straight_line_time_s"));
  s.goal_time_s = numbersFrom(row.at("goal_time_s"));
  s.at_goal_at_end = row.at("at_goal_at_end").get<int>();
  s.never_reached = row.at("never_reached").get<int>();
  s.goal_time_ratio_mean = numberFrom(row.at("goal_time_ratio_mean"));
  s.success = row.at("success").get<bool>();
  s.solves = row.at("solves").get<int>();
  s.fallbacks = row.at("fallbacks").get<int>();
  s.step_cpu_s = row.at("step_cpu_s").get<double>();
  s.sim_duration_s = row.at("sim_duration_s").get<double>();
  return run;
}

void runOne(CollisionRun* run) {
  ClosedLoopOptions loop;
  loop.plan_every_steps = 0;
  const ClosedLoopResult result = runClosedLoop(run->scenario, loop);
  run->score = scoreCollisionRun(run->scenario, result.reports);
  run->wall_time_s = result.wall_time_s;
  run->done = true;
}

std::string failureText(const CollisionRun& run, const std::string& what) {
  return "N=" + std::to_string(run.agents) + " " + run.mode + " seed " + std::to_string(run.seed) +
         ": " + what;
}

// Writes all of text to fd; false on an error.
bool writeAll(int fd, const std::string& text) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    written += static_cast<std::size_t>(n);
  }
  return true;
}

// Worker process: runs w, w + J, ... and writes one JSON line per run (or {"index", "error"}).
[[noreturn]] void workerMain(std::vector<CollisionRun>* runs, int worker, int jobs, int fd) {
  int status = 0;
  for (std::size_t i = static_cast<std::size_t>(worker); i < runs->size();
       i += static_cast<std::size_t>(jobs)) {
    CollisionRun& run = (*runs)[i];
    json line;
    try {
      runOne(&run);
      line = runToJson(run);
    } catch (const std::exception& error) {
      line = {{"index", run.index}, {"error", error.what()}};
    }
    if (!writeAll(fd, line.dump() + "\n")) {
      status = 1;
      break;
    }
  }
  ::close(fd);
  ::_exit(status);  // no atexit handlers or static destructors of the parent's copy
}

// Runs every run, in this process (jobs == 1) or in `jobs` forked workers; on_done is called in
// this process once per finished run, in the order they finish. Returns what failed (runs that
// threw, workers that died); the other runs are still done.
std::vector<std::string> runAll(std::vector<CollisionRun>* runs, int jobs,
                                const std::function<void(const CollisionRun&)>& on_done) {
  std::vector<std::string> failures;
  if (jobs <= 1 || runs->size() <= 1) {
    for (CollisionRun& run : *runs) {
      try {
        runOne(&run);
        on_done(run);
      } catch (const std::exception& error) {
        failures.push_back(failureText(run, error.what()));
      }
    }
    return failures;
  }
  jobs = std::min<int>(jobs, static_cast<int>(runs->size()));
  std::fflush(nullptr);
  std::vector<pollfd> pipes;
  std::vector<pid_t> children;
  std::vector<std::string> buffers(static_cast<std::size_t>(jobs));
  std::vector<bool> reported(runs->size(), false);
  for (int w = 0; w < jobs; ++w) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(fds[0]);
      for (const pollfd& other : pipes) ::close(other.fd);  // the earlier workers' read ends
      workerMain(runs, w, jobs, fds[1]);
    }
    ::close(fds[1]);
    pipes.push_back({fds[0], POLLIN, 0});
    children.push_back(pid);
  }
  int open = jobs;
  while (open > 0) {
    if (::poll(pipes.data(), pipes.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t w = 0; w < pipes.size(); ++w) {
      if (pipes[w].fd < 0 || pipes[w].revents == 0) continue;
      char chunk[4096];
      const ssize_t n = ::read(pipes[w].fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        ::close(pipes[w].fd);
        pipes[w].fd = -1;
        --open;
        continue;
      }
      buffers[w].append(chunk, static_cast<std::size_t>(n));
      for (std::size_t end; (end = buffers[w].find('\n')) != std::string::npos;) {
        const json line = json::parse(buffers[w].substr(0, end));
        buffers[w].erase(0, end + 1);
        CollisionRun& run = (*runs)[line.at("index").get<std::size_t>()];
        reported[static_cast<std::size_t>(run.index)] = true;
        if (line.contains("error")) {
          failures.push_back(failureText(run, line.at("error").get<std::string>()));
          continue;
        }
        const CollisionRun received = runFromJson(line);
        run.score = received.score;
        run.wall_time_s = received.wall_time_s;
        run.done = true;
        on_done(run);
      }
    }
  }
  for (std::size_t w = 0; w < children.size(); ++w) {
    int status = 0;
    while (::waitpid(children[w], &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      failures.push_back("worker " + std::to_string(w) + " (pid " + std::to_string(children[w]) +
                         ") " +
                         (WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                              : "exited with " + std::to_string(WEXITSTATUS(status))));
    }
  }
  for (const CollisionRun& run : *runs) {
    if (!reported[static_cast<std::size_t>(run.index)]) {
      failures.push_back(failureText(run, "no result (its worker stopped first)"));
    }
  }
  return failures;
}

struct CollisionSummary {
  int agents = 0;
  double radius_m = 0.0;
  std::string mode;
  int runs = 0;
  int successes = 0;
  int inside_safety_runs = 0;  // some pair closer than R_min
  int deep_intrusion_runs = 0;
  std::vector<double> min_separations_m;  // per run
  double goal_ratio_sum = 0.0;
  int goal_ratio_count = 0;
  int agent_runs = 0;      // scored agents over all runs
  int never_reached = 0;   // of them
  std::int64_t solves = 0;
  std::int64_t fallbacks = 0;
  double step_cpu_s = 0.0;
  double sim_duration_s = 0.0;
  double wall_time_s = 0.0;
};

std::vector<CollisionSummary> summarise(const std::vector<CollisionRun>& runs) {
  std::vector<CollisionSummary> summaries;
  std::map<std::pair<int, std::string>, std::size_t> slot;
  for (const CollisionRun& run : runs) {
    if (!run.done) continue;
    const auto key = std::make_pair(run.agents, run.mode);
    if (slot.count(key) == 0) {
      slot[key] = summaries.size();
      summaries.emplace_back();
      summaries.back().agents = run.agents;
      summaries.back().radius_m = run.radius_m;
      summaries.back().mode = run.mode;
    }
    CollisionSummary& s = summaries[slot[key]];
    const CollisionRunScore& score = run.score;
    ++s.runs;
    s.successes += score.success ? 1 : 0;
    s.inside_safety_runs += score.separated ? 0 : 1;
    s.deep_intrusion_runs += score.deep_intrusion ? 1 : 0;
    s.min_separations_m.push_back(score.min_separation_m);
    for (std::size_t a = 0; a < score.goal_time_s.size(); ++a) {
      if (std::isnan(score.goal_time_s[a])) continue;
      s.goal_ratio_sum += score.goal_time_s[a] / score.straight_line_time_s[a];
      ++s.goal_ratio_count;
    }
    s.agent_runs += static_cast<int>(score.scored_agents.size());
    s.never_reached += score.never_reached;
    s.solves += score.solves;
    s.fallbacks += score.fallbacks;
    s.step_cpu_s += score.step_cpu_s;
    s.sim_duration_s += score.sim_duration_s;
    s.wall_time_s += run.wall_time_s;
  }
  return summaries;
}

json summaryToJson(const CollisionSummary& s) {
  return {{"agents", s.agents},
          {"radius_m", s.radius_m},
          {"mode", s.mode},
          {"runs", s.runs},
          {"successes", s.successes},
          {"success_rate", static_cast<double>(s.successes) / s.runs},
          {"runs_inside_safety_radius", s.inside_safety_runs},
          {"runs_inside_deep_intrusion_radius", s.deep_intrusion_runs},
          {"min_separation_min_m", number(quantile(s.min_separations_m, 0.0))},
          {"min_separation_p5_m", number(quantile(s.min_separations_m, 0.05))},
          {"min_separation_median_m", number(quantile(s.min_separations_m, 0.5))},
          {"goal_time_ratio_mean",
           number(s.goal_ratio_count > 0 ? s.goal_ratio_sum / s.goal_ratio_count : kNan)},
          {"agent_runs", s.agent_runs},
          {"never_reached", s.never_reached},
          {"solves", s.solves},
          {"fallbacks", s.fallbacks},
          {"cpu_s_per_sim_s", number(s.step_cpu_s / s.sim_duration_s)},
          {"wall_time_s", s.wall_time_s}};
}

std::string markdownTable(const std::vector<CollisionSummary>& summaries,
                          const CollisionScoreOptions& scoring) {
  char deep[32];
  std::snprintf(deep, sizeof deep, "%g", scoring.deep_intrusion_fraction);
  std::string table = "| N | R m | mode | runs | success | runs < " + std::string(deep) +
                      " R_min | min separation m (min / p5 / median) | time to goal / "
                      "straight line (mean) | never reached | fallbacks / solves | CPU s per "
                      "sim. s |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CollisionSummary& s : summaries) {
    const double ratio = s.goal_ratio_count > 0 ? s.goal_ratio_sum / s.goal_ratio_count : kNan;
    char ratio_text[32] = "-";  // nobody reached a goal
    if (!std::isnan(ratio)) std::snprintf(ratio_text, sizeof ratio_text, "%.3f", ratio);
    char row[512];
    std::snprintf(row, sizeof row,
                  "| %d | %g | %s | %d | %.0f %% (%d) | %d | %.2f / %.2f / %.2f | %s | %d of %d | "
                  "%lld / %lld | %.3f |\n",
                  s.agents, s.radius_m, s.mode.c_str(), s.runs, 100.0 * s.successes / s.runs,
                  s.successes, s.deep_intrusion_runs, quantile(s.min_separations_m, 0.0),
                  quantile(s.min_separations_m, 0.05), quantile(s.min_separations_m, 0.5), ratio_text,
                  s.never_reached, s.agent_runs, static_cast<long long>(s.fallbacks),
                  static_cast<long long>(s.solves), s.step_cpu_s / s.sim_duration_s);
    table += row;
  }
  return table;
}

std::string clockText(double seconds) {
  const long total = std::lround(seconds);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  return text;
}

}  // namespace

double defaultCrossingRadius_m(int agents) {
  return agents <= 4 ? 30.0 : agents <= 8 ? 40.0 : 50.0;
}

CollisionRunScore scoreCollisionRun(const ScenarioSettings& scenario,
                                    const std::vector<AgentStepReport>& reports,
                                    const CollisionScoreOptions& options) {
  CollisionRunScore score;
  RunData run;
  run.steps = reports;
  const RunMetrics metrics = analyseRun(scenario, run).metrics;
  score.safety_radius_m = scenario.collision.safety_radius_m;
  score.min_separation_m = metrics.min_separation_m;
  score.min_separation_pair[0] = metrics.min_separation_pair[0];
  score.min_separation_pair[1] = metrics.min_separation_pair[1];
  score.min_separation_time_s = metrics.min_separation_time_s;
  score.separated = !(metrics.min_separation_m < score.safety_radius_m);
  score.deep_intrusion =
      metrics.min_separation_m < options.deep_intrusion_fraction * score.safety_radius_m;
  score.solves = static_cast<int>(reports.size());
  score.fallbacks = metrics.solver_fallbacks;
  score.sim_duration_s = metrics.sim_duration_s;
  for (const AgentStepReport& r : reports) score.step_cpu_s += r.step_cpu_time_s;

  const RunGrid grid(scenario, reports);
  double ratio_sum = 0.0;
  int ratio_count = 0;
  bool all_at_goal = true;
  for (const AgentSettings& agent : scenario.agents) {
    const bool own_path = agent.role == AgentRole::kIndependent ||
                          (agent.role == AgentRole::kLeader && scenario.mission.waypoints_m.size() >= 2);
    if (!own_path) continue;
    const WaypointPath path = referencePath(scenario, agent.id);
    const std::vector<Vector2>& waypoints = path.waypoints();
    const Vector2 end_m = waypoints.back();
    const Vector2 direction = (end_m - waypoints[waypoints.size() - 2]).normalized();
    const auto at_goal = [&](const State& state) {
      const Vector2 from_end_m = Vector2(state(kX), state(kY)) - end_m;
      return from_end_m.norm() <= options.goal_tolerance_m || from_end_m.dot(direction) >= 0.0;
    };
    const int a = grid.agentIndex(agent.id);
    double goal_time_s = kNan;
    const AgentStepReport* last = nullptr;
    for (int t = 0; t < grid.timeCount(); ++t) {
      const AgentStepReport* report = grid.at(t, a);
      if (report == nullptr) continue;
      last = report;
      if (std::isnan(goal_time_s) && at_goal(report->state)) goal_time_s = grid.time_s(t);
    }
    const bool at_goal_at_end = last != nullptr && at_goal(last->state);
    score.scored_agents.push_back(agent.id);
    score.straight_line_time_s.push_back(path.arrivalTime());
    score.goal_time_s.push_back(goal_time_s);
    score.at_goal_at_end += at_goal_at_end ? 1 : 0;
    all_at_goal = all_at_goal && at_goal_at_end;
    if (std::isnan(goal_time_s)) {
      ++score.never_reached;
    } else {
      ratio_sum += goal_time_s / path.arrivalTime();
      ++ratio_count;
    }
  }
  score.goal_time_ratio_mean = ratio_count > 0 ? ratio_sum / ratio_count : kNan;
  score.success = score.separated && all_at_goal;
  return score;
}

CLI::App* addCollisionBenchmarkCommand(CLI::App* app, CollisionBenchmarkOptions* options) {
  CLI::App* command = app->add_subcommand(
      "collision",
      "collision success rate over random crossings: N agents x modes x seeds, in-process closed "
      "loops");
  command->add_option("--base", options->base_path,
                      "scenario that gives every section but the agents and the duration")
      ->capture_default_str();
  command->add_option("--agents", options->agents, "numbers of agents N, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(2, scenario::kMaxGeneratedAgents))
      ->capture_default_str();
  command->add_option("--seeds", options->seeds, "number of seeds S per (N, mode)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  command->add_option("--first-seed", options->first_seed,
                      "seeds F..F+S-1 (other crossings than the ones a setting was chosen on)")
      ->check(CLI::Range(1, 1000000000))
      ->capture_default_str();
  command->add_option("--radius-m", options->radius_m,
                      "crossing radius: one for every N, or one per --agents value (default: 30 m "
                      "for N <= 4, 40 m for N <= 8, 50 m above)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  command->add_option("--modes", options->modes, "collision.mode values, comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember(settingNames<CollisionMode>()))
      ->capture_default_str();
  command->add_option("--duration-s", options->duration_s,
                      "simulated time of every run (default: the generated one, longest "
                      "straight-line time + 10 s)")
      ->check(CLI::PositiveNumber);
  command->add_option("--jobs", options->jobs, "worker processes (fork), each taking every J-th run")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  command->add_option("--json", options->json_path, "file for every run and the summary")
      ->capture_default_str();
  command->callback([options] {
    if (options->radius_m.size() > 1 && options->radius_m.size() != options->agents.size()) {
      throw CLI::ValidationError(
          "--radius-m", std::to_string(options->radius_m.size()) + " radii for " +
                            std::to_string(options->agents.size()) +
                            " --agents values; expected one radius for every N or one per "
                            "--agents value");
    }
  });
  return command;
}

int runCollisionBenchmark(const CollisionBenchmarkOptions& options, std::ostream& out,
                          std::ostream& err) {
  const ScenarioSettings base = loadScenarioFile(options.base_path);
  const CollisionScoreOptions scoring;
  // Every scenario first, so that a radius too small for its N stops us before any run.
  std::vector<CollisionRun> runs;
  for (std::size_t n = 0; n < options.agents.size(); ++n) {
    const int agents = options.agents[n];
    const double radius_m = options.radius_m.empty()      ? defaultCrossingRadius_m(agents)
                            : options.radius_m.size() == 1 ? options.radius_m[0]
                                                           : options.radius_m[n];
    for (const std::string& mode : options.modes) {
      for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
        scenario::RandomCrossingOptions crossing;
        crossing.agents = agents;
        crossing.radius_m = radius_m;
        crossing.seed = static_cast<std::uint64_t>(seed);
        ScenarioSettings settings = scenario::randomCrossing(base, crossing).settings;
        settings.collision.mode = requireSettingName<CollisionMode>("--modes", mode);
        if (options.duration_s > 0.0) settings.duration_s = options.duration_s;
        validateScenario(settings);
        CollisionRun run;
        run.index = static_cast<int>(runs.size());
        run.agents = agents;
        run.radius_m = radius_m;
        run.mode = mode;
        run.seed = crossing.seed;
        run.scenario_name = settings.name + "_" + mode;
        run.duration_s = settings.duration_s;
        run.scenario = std::move(settings);
        runs.push_back(std::move(run));
      }
    }
  }
  err << "collision benchmark: " << runs.size() << " runs (" << options.agents.size()
      << " agent counts x " << options.modes.size() << " modes x " << options.seeds
      << " seeds from " << options.first_seed << ") on " << options.base_path << ", " << options.jobs << " job(s)\n"
      << std::flush;

  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  const int width = static_cast<int>(std::to_string(runs.size()).size());
  const std::vector<std::string> failures = runAll(&runs, options.jobs, [&](const CollisionRun& run) {
    ++done;
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char line[256];
    std::snprintf(line, sizeof line,
                  "  [%*d/%zu] N=%d %s seed %llu: min separation %.2f m, success %s, %.1f s "
                  "(elapsed %s)\n",
                  width, done, runs.size(), run.agents, run.mode.c_str(),
                  static_cast<unsigned long long>(run.seed), run.score.min_separation_m,
                  run.score.success ? "yes" : "no", run.wall_time_s, clockText(elapsed_s).c_str());
    err << line << std::flush;
  });

  const std::vector<CollisionSummary> summaries = summarise(runs);
  out << markdownTable(summaries, scoring);

  json document = {{"benchmark", "collision"},
                   {"base", options.base_path},
                   {"seeds", options.seeds},
                   {"first_seed", options.first_seed},
                   {"duration_s", number(options.duration_s > 0.0 ? options.duration_s : kNan)},
                   {"jobs", options.jobs},
                   {"goal_tolerance_m", scoring.goal_tolerance_m},
                   {"deep_intrusion_fraction", scoring.deep_intrusion_fraction},
                   {"runs", json::array()},
                   {"summary", json::array()},
                   {"failures", failures}};
  for (const CollisionRun& run : runs) {
    if (run.done) document["runs"].push_back(runToJson(run));
  }
  for (const CollisionSummary& s : summaries) document["summary"].push_back(summaryToJson(s));
  const std::filesystem::path parent = std::filesystem::path(options.json_path).parent_path();
  std::error_code ignored;  // a failure shows as the file not opening
  if (!parent.empty()) std::filesystem::create_directories(parent, ignored);
  std::ofstream file(options.json_path);
  file << document.dump(1) << "\n";
  file.close();
  if (!file) {
    err << "dnmpc-bench: cannot write " << options.json_path << "\n";
    return 1;
  }
  out << "wrote " << options.json_path << "\n";
  for (const std::string& failure : failures) err << "dnmpc-bench: failed: " << failure << "\n";
  return failures.empty() ? 0 : 1;
}

}  // namespace dnmpc::bench
