#include "tools/report/report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "common/analysis/small_gain_cycles.h"
#include "common/settings/scenario_yaml.h"
#include "tests/common/analysis/synthetic_run.h"
#include "tests/support/run_files.h"
#include "tools/report/compare.h"

namespace dnmpc::report {
namespace {

namespace fs = std::filesystem;

using dnmpc::testing::readFile;

std::string syntheticRunDirectory(const std::string& name,
                                  std::optional<CodecKind> codec_kind = std::nullopt) {
  const std::string dir = dnmpc::testing::freshDirectory(name);
  const dnmpc::testing::SyntheticPairRun pair = dnmpc::testing::syntheticPairRun();
  ScenarioSettings scenario = dnmpc::testing::leaderFollowerScenario();
  if (codec_kind) scenario.codec.kind = *codec_kind;
  dnmpc::testing::writeRun(dir, scenarioToYaml(scenario), pair.steps, pair.packets);
  return dir;
}

ReportOptions optionsFor(const std::string& dir) {
  ReportOptions options;
  options.run_directory = dir;
  options.metrics.settle_time_s = 0.0;
  return options;
}

// Runs the dnmpc-report executable; returns its exit status, output in *output.
int runReportExecutable(const std::string& arguments, std::string* output) {
  FILE* pipe =
      popen((std::string(DNMPC_REPORT_EXECUTABLE) + " " + arguments + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output->append(buffer);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReportTest, MetricsJsonHasEveryKey) {
  const std::string dir = syntheticRunDirectory("report_keys");
  ReportOptions options = optionsFor(dir);
  options.plots = false;
  std::ostringstream log;
  const ReportResult result = writeReport(options, log);
  EXPECT_EQ(result.exit_code, 0);
  const Json metrics = Json::parse(readFile(dir + "/metrics.json"));
  for (const char* key : {"sim_duration_s",
                          "min_separation_m",
                          "min_separation_pair",
                          "collisions",
                          "max_input_violation_n",
                          "max_yaw_rate_violation_radps",
                          "formation_error_rms_m",
                          "packets_sent",
                          "packets_delivered",
                          "packets_dropped",
                          "mean_delay_s",
                          "max_delay_s",
                          "payload_floats",
                          "raw_floats",
                          "compression_factor",
                          "wire_bytes_mean",
                          "codec_position_rms_m",
                          "solve_ms_p50",
                          "solve_ms_p99",
                          "solver_fallbacks",
                          "cpu_s_per_sim_s",
                          "small_gain_pointwise_lemma2_fraction",
                          "small_gain_decrease_steps",
                          "small_gain_decrease_fraction",
                          "small_gain_decrease_corner_fraction",
                          "agents",
                          "drop_reasons",
                          "solver_status_counts",
                          "formation_error_window",
                          "small_gain_edges",
                          "small_gain_cycles",
                          "small_gain_cycles_corrected",
                          "small_gain_edges_corrected"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
  }
  // The hand-computed values of the synthetic pair survive the JSON.
  EXPECT_NEAR(metrics.at("min_separation_m").get<double>(), std::sqrt(109.0), 1e-9);
  EXPECT_NEAR(metrics.at("formation_error_rms_m").get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(metrics.at("mean_delay_s").get<double>(), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(metrics.at("packets_dropped").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(metrics.at("drop_reasons").at("late").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(metrics.at("min_separation_pair")[1].get<double>(), 2.0);
  EXPECT_TRUE(metrics.at("synchronisation_time_s").is_null());  // NaN is written as null
  // Keys in the order the report writes them.
  EXPECT_EQ(metrics.begin().key(), "scenario");
  EXPECT_EQ(metrics.at("agents").size(), 2u);
  EXPECT_TRUE(fs::is_regular_file(dir + "/report_data/series.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir + "/report_data/plot_info.json"));
  const std::string markdown = readFile(dir + "/report.md");
  EXPECT_NE(markdown.find("# Run report: synthetic_pair"), std::string::npos);
  EXPECT_NE(markdown.find("No figures"), std::string::npos);
}

// A multi-process real-time run's daemon.csv: metrics.json gets its timing from t = 5 s (the
// docs/benchmarks.md's "from 5 s" figures); a daemon.csv it cannot read costs that block only.
TEST(ReportTest, RealTimeRunsGetTheirTimingFromFiveSeconds) {
  const std::string dir = syntheticRunDirectory("report_real_time");
  const std::string header =
      "t_s,agent,step,mode,tick_lateness_ms,step_wall_ms,overrun,overrun_count,deadline_missed,"
      "delivery_timeouts,silent_neighbours,command_delay_ms,measurement_age_ms,predicted_ms,"
      "skipped_before,process_cpu_s\n";
  {
    std::ofstream daemon(dir + "/daemon.csv");
    daemon << header << "1,1,10,realtime,0,150,1,1,1,0,,150,0,0,2,0.5\n"
           << "5,1,50,realtime,0,120,1,2,1,0,,120,0,0,1,1.0\n"
           << "5,2,50,realtime,0,20,0,0,0,0,,20,0,0,0,2.0\n"
           << "5.1,1,51,realtime,0,30,0,2,0,0,,30,0,0,0,1.004\n"
           << "5.1,2,51,realtime,0,30,0,0,0,0,,30,0,0,0,2.002\n";
  }
  ReportOptions options = optionsFor(dir);
  options.plots = false;
  std::ostringstream log;
  ASSERT_EQ(writeReport(options, log).exit_code, 0) << log.str();
  const Json timing = Json::parse(readFile(dir + "/metrics.json")).at("real_time_after_5s");
  EXPECT_DOUBLE_EQ(timing.at("after_s").get<double>(), 5.0);
  EXPECT_EQ(timing.at("agent_steps").get<int>(), 4);
  EXPECT_EQ(timing.at("overruns").get<int>(), 1);
  EXPECT_DOUBLE_EQ(timing.at("overrun_rate").get<double>(), 0.25);
  EXPECT_EQ(timing.at("skipped_steps").get<int>(), 1);
  EXPECT_DOUBLE_EQ(timing.at("max_command_delay_ms").get<double>(), 120.0);
  // The agent processes' CPU from 5 s: 0.004 + 0.002 CPU s over 0.1 + 0.1 simulated s.
  EXPECT_EQ(timing.at("cpu_agents").get<int>(), 2);
  EXPECT_NEAR(timing.at("cpu_s_per_sim_s_per_agent").get<double>(), 0.03, 1e-9);

  {
    std::ofstream daemon(dir + "/daemon.csv");
    daemon << header << "5,1,50,sometimes,0,120,1,2,1,0,,120,0,0,1,1.0\n";
  }
  std::ostringstream bad_log;
  ASSERT_EQ(writeReport(options, bad_log).exit_code, 0) << bad_log.str();
  const Json metrics = Json::parse(readFile(dir + "/metrics.json"));
  EXPECT_FALSE(metrics.contains("real_time_after_5s"));
  EXPECT_TRUE(metrics.contains("collisions"));
  EXPECT_NE(bad_log.str().find("no real-time timing in metrics.json"), std::string::npos)
      << bad_log.str();
  EXPECT_NE(bad_log.str().find("daemon.csv"), std::string::npos) << bad_log.str();
}

// The curves of Fig. 3's cycle panels on a hand-made 2-cycle whose two gains differ, so that
// the order of the composition shows: gamma_21(r) = 8 sqrt(r) + 2 r and gamma_12(r) =
// 4 sqrt(r) + 2 r (Remark 1 with N_p = 5, k = 1, lambda_S = 1, lambda_Q = 0.25, w_max 1 and 2).
// Cycle 1-2 composes gamma_12 o gamma_21 (small_gain_cycles.h).
TEST(ReportTest, CycleCurvesAreTheComposedGainsInTheCyclesOrder) {
  const Topology topology({1, 2}, {{2}, {1}});
  SmallGainAgentParameters one;
  one.lambda_s_max = 1.0;
  one.lambda_q_min = 0.25;
  one.neighbour_bound = 1.0;
  SmallGainAgentParameters two = one;
  two.neighbour_bound = 2.0;
  RunAnalysis analysis;
  analysis.small_gain = makeSmallGainNetwork(topology, {one, two}, 5, 1.0);
  ASSERT_DOUBLE_EQ(analysis.small_gain.agents[0].edges[0].gain.sqrt_coefficient, 4.0);
  ASSERT_DOUBLE_EQ(analysis.small_gain.agents[1].edges[0].gain.sqrt_coefficient, 8.0);
  analysis.small_gain_corrected = analysis.small_gain;  // the same curves under the other name
  analysis.small_gain_corrected.gains = SmallGainGains::kCorrected;
  analysis.metrics.small_gain_cycles = checkSmallGainCycles(analysis.small_gain, 100.0);
  analysis.metrics.small_gain_cycles_corrected = analysis.metrics.small_gain_cycles;
  const std::string path = dnmpc::testing::freshDirectory("report_cycle_curves") + "/c.csv";
  writeCycleCurvesCsv(path, analysis, 5);
  const auto rows = dnmpc::testing::readCsv(path);
  ASSERT_EQ(rows.size(), 10u);  // 5 samples x 2 gain sets
  const int r_column = dnmpc::testing::columnIndex(path, "r");
  const int composed_column = dnmpc::testing::columnIndex(path, "composed");
  for (const auto& row : rows) {
    const double r = std::stod(row[r_column]);
    const double inner = 8.0 * std::sqrt(r) + 2.0 * r;
    EXPECT_NEAR(std::stod(row[composed_column]), 4.0 * std::sqrt(inner) + 2.0 * inner,
                1e-7 * (1.0 + inner))
        << r;
  }
  EXPECT_DOUBLE_EQ(std::stod(rows.back()[r_column]), 100.0);  // up to R
  // At most max_cycles cycles are drawn.
  writeCycleCurvesCsv(path, analysis, 5, 0);
  EXPECT_TRUE(dnmpc::testing::readCsv(path).empty());
}

TEST(ReportTest, CycleCurvesComposeTheGainsOfMetricsJson) {
  // The synthetic pair hears each other: one cycle 1-2, checked with both gain sets. The
  // curves behind Fig. 3's cycle panels must be gamma_12(gamma_21(r)) with the gains that
  // metrics.json lists, composed here by hand.
  const std::string dir = syntheticRunDirectory("report_cycles");
  ReportOptions options = optionsFor(dir);
  options.plots = false;
  std::ostringstream log;
  ASSERT_EQ(writeReport(options, log).exit_code, 0);
  const Json metrics = Json::parse(readFile(dir + "/metrics.json"));
  EXPECT_EQ(metrics.at("small_gain_cycles").at("gains"), "remark_1");
  EXPECT_EQ(metrics.at("small_gain_cycles_corrected").at("gains"), "corrected");
  EXPECT_DOUBLE_EQ(metrics.at("small_gain_cycles_corrected").at("k").get<double>(), 0.0);
  ASSERT_EQ(metrics.at("small_gain_cycles_corrected").at("cycles").size(), 1u);
  const auto gain = [&](const char* key, int agent, double r) {
    for (const Json& e : metrics.at(key)) {
      if (e.at("agent") == agent) {
        return e.at("sqrt_coefficient").get<double>() * std::sqrt(r) +
               e.at("linear_coefficient").get<double>() * r;
      }
    }
    ADD_FAILURE() << "no edge of agent " << agent << " in " << key;
    return 0.0;
  };
  const std::string path = dir + "/report_data/small_gain_cycles.csv";
  const auto rows = dnmpc::testing::readCsv(path);
  ASSERT_FALSE(rows.empty());
  const int gains_column = dnmpc::testing::columnIndex(path, "gains");
  const int cycle_column = dnmpc::testing::columnIndex(path, "cycle");
  const int r_column = dnmpc::testing::columnIndex(path, "r");
  const int composed_column = dnmpc::testing::columnIndex(path, "composed");
  std::map<std::string, int> per_gains;
  for (const auto& row : rows) {
    EXPECT_EQ(row[cycle_column], "1-2");
    const std::string& gains = row[gains_column];
    const char* edges = gains == "corrected" ? "small_gain_edges_corrected" : "small_gain_edges";
    const double r = std::stod(row[r_column]);
    const double expected = gain(edges, 1, gain(edges, 2, r));
    EXPECT_NEAR(std::stod(row[composed_column]), expected, 1e-8 * std::max(1.0, expected)) << r;
    ++per_gains[gains];
  }
  EXPECT_EQ(per_gains["remark_1"], 80);
  EXPECT_EQ(per_gains["corrected"], 80);
  const std::string markdown = readFile(dir + "/report.md");
  EXPECT_NE(markdown.find("cycle condition with the gains in the correct orientation"),
            std::string::npos);
}

TEST(ReportTest, WithoutMatplotlibTheReportSaysSoAndSucceeds) {
  const std::string dir = syntheticRunDirectory("report_no_python");
  ReportOptions options = optionsFor(dir);
  options.python = "/nonexistent/python3";
  std::ostringstream log;
  const ReportResult result = writeReport(options, log);
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_FALSE(result.plots_made);
  EXPECT_NE(log.str().find("warning: no figures"), std::string::npos) << log.str();
  EXPECT_NE(readFile(dir + "/report.md").find("cannot import matplotlib"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir + "/metrics.json"));
}

TEST(ReportTest, FiguresWhenMatplotlibIsThere) {
  if (!pythonHasMatplotlib("/usr/bin/python3")) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  }
  ASSERT_FALSE(findPlotScript("").empty());
  const std::string dir = syntheticRunDirectory("report_figures");
  std::ostringstream log;
  const ReportResult result = writeReport(optionsFor(dir), log);
  ASSERT_TRUE(result.plots_made) << result.plot_note << log.str();
  for (const char* figure :
       {"fig1_trajectories.png", "fig2_states.png", "fig3_small_gain.png", "separation.png",
        "delays.png", "codec_error.png", "solve_times.png", "fig3_small_gain_cycles.png"}) {
    const fs::path path = fs::path(dir) / "figures" / figure;
    ASSERT_TRUE(fs::is_regular_file(path)) << path;
    EXPECT_GT(fs::file_size(path), 1000u) << path;
  }
  EXPECT_NE(readFile(dir + "/report.md").find("](figures/fig3_small_gain.png)"), std::string::npos);
}

// While the plotting script draws, the log says how far it has got. A stand-in script (plain
// python, no matplotlib needed) writes one figure and then takes 7 s over the next.
TEST(ReportTest, ShowsProgressWhileTheFiguresAreDrawn) {
  if (!pythonHasMatplotlib("/usr/bin/python3")) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (the report only draws with it)";
  }
  const std::string dir = syntheticRunDirectory("report_progress");
  const std::string script = dir + "/slow_plot.py";
  std::ofstream(script) << "import os, sys, time\n"
                           "figures = os.path.join(sys.argv[1], 'figures')\n"
                           "os.makedirs(figures, exist_ok=True)\n"
                           "open(os.path.join(figures, 'first.png'), 'w').write('x')\n"
                           "time.sleep(7)\n"
                           "open(os.path.join(figures, 'second.png'), 'w').write('x')\n";
  ReportOptions options = optionsFor(dir);
  options.plot_script = script;
  std::ostringstream log;
  const ReportResult result = writeReport(options, log);
  EXPECT_TRUE(result.plots_made) << result.plot_note;
  EXPECT_NE(log.str().find("dnmpc-report: drawing the figures"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("drawing: 1 figure files written after"), std::string::npos) << log.str();
}

TEST(ReportTest, ExecutableNamesFileLineAndColumnOfBadInput) {
  const std::string dir = syntheticRunDirectory("report_bad_csv");
  std::string text = readFile(dir + "/trajectories.csv");
  // Line 3 is the second step row; its fourth field is vx_mps.
  std::size_t start = 0;
  for (int line = 1; line < 3; ++line) start = text.find('\n', start) + 1;
  std::size_t field = start;
  for (int comma = 0; comma < 3; ++comma) field = text.find(',', field) + 1;
  text.replace(field, text.find(',', field) - field, "fast");
  std::ofstream(dir + "/trajectories.csv", std::ios::trunc) << text;
  std::string output;
  EXPECT_EQ(runReportExecutable(dir + " --no-plots", &output), 2);
  EXPECT_NE(output.find("trajectories.csv:3:4: (vx_mps) expected a number, found 'fast'"),
            std::string::npos)
      << output;
}

TEST(ReportTest, ExecutableRejectsABadScenarioWithItsLine) {
  const std::string dir = syntheticRunDirectory("report_bad_yaml");
  std::ofstream(dir + "/scenario.yaml", std::ios::trunc) << "name: x\nduration_s: -3\n";
  std::string output;
  EXPECT_EQ(runReportExecutable(dir + " --no-plots", &output), 2);
  EXPECT_NE(output.find("scenario.yaml:"), std::string::npos) << output;
  EXPECT_NE(output.find("duration_s"), std::string::npos) << output;
  output.clear();
  EXPECT_EQ(runReportExecutable("/nonexistent/run --no-plots", &output), 2);
  EXPECT_NE(output.find("/nonexistent/run: not a directory"), std::string::npos) << output;
  output.clear();
  EXPECT_EQ(runReportExecutable("--help", &output), 0);
  EXPECT_NE(output.find("--small-gain-k"), std::string::npos);
}

// The replay: one frame per logged step of a short run, FRAME_PX square, and the frames where
// the pair is closer than R_min (steps 7..13 here, computed from the positions written) are
// exactly the ones drawn with it highlighted.
TEST(ReportTest, ReplayHasAFramePerStepAndHighlightsThePairInsideRmin) {
  if (!pythonHasMatplotlib("/usr/bin/python3")) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  }
  const std::string dir = dnmpc::testing::freshDirectory("report_replay");
  std::vector<AgentStepReport> steps;
  std::vector<PacketEvent> packets;
  std::vector<std::string> expected;  // per frame: "1-2" or ""
  const double r_min = dnmpc::testing::leaderFollowerScenario().collision.safety_radius_m;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    const double x2 = -10.0 + 1.0 * k;
    steps.push_back(dnmpc::testing::stepReport(1, t, 0.0, 0.0));
    steps.push_back(dnmpc::testing::stepReport(2, t, x2, 3.0));
    packets.push_back(dnmpc::testing::packetEvent(PacketEventKind::kAccepted, t, 2, 1, 0.1));
    expected.push_back(std::hypot(x2, 3.0) < r_min ? "1-2" : "");
  }
  ASSERT_EQ(std::count(expected.begin(), expected.end(), "1-2"), 7);
  dnmpc::testing::writeRun(dir, scenarioToYaml(dnmpc::testing::leaderFollowerScenario()), steps,
                           packets);
  std::ostringstream log;
  const ReportResult result = writeReport(optionsFor(dir), log);
  ASSERT_TRUE(result.plots_made) << result.plot_note << log.str();
  const std::string gif = dir + "/figures/replay.gif";
  ASSERT_TRUE(fs::is_regular_file(gif)) << log.str();
  EXPECT_NE(readFile(dir + "/report.md").find("](figures/replay.gif)"), std::string::npos);

  // Decoded as an image sequence (Pillow, which Debian's matplotlib depends on).
  std::string decoded;
  FILE* pipe = popen(("/usr/bin/python3 -c \"from PIL import Image; im = Image.open('" + gif +
                      "'); print(im.format, im.size[0], im.size[1], im.n_frames)\" 2>&1")
                         .c_str(),
                     "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) decoded += buffer;
  ASSERT_EQ(pclose(pipe), 0) << decoded;
  EXPECT_EQ(decoded, "GIF 480 480 20\n");

  std::istringstream frames(readFile(dir + "/report_data/replay_frames.csv"));
  std::string line;
  std::getline(frames, line);
  EXPECT_EQ(line, "frame,t_s,pairs_inside_rmin");
  std::vector<std::string> drawn;
  while (std::getline(frames, line)) drawn.push_back(line.substr(line.rfind(',') + 1));
  EXPECT_EQ(drawn, expected);

  // --no-replay: the other figures, no animation.
  fs::remove(gif);
  ReportOptions without = optionsFor(dir);
  without.replay = false;
  ASSERT_TRUE(writeReport(without, log).plots_made);
  EXPECT_FALSE(fs::exists(gif));
}

// Two runs of one scenario with different codecs: both listed, codec.kind (and nothing else)
// named as the difference with each value, every metric in adjacent columns.
TEST(CompareTest, ListsBothRunsAndTheScenarioKeysThatDiffer) {
  const std::string a = syntheticRunDirectory("compare_a", CodecKind::kNeuralNetwork);
  const std::string b = syntheticRunDirectory("compare_b", CodecKind::kChebyshev);
  CompareOptions options;
  options.runs = {a, b};
  options.out_path = dnmpc::testing::freshDirectory("compare_out") + "/compare.md";
  options.metrics.settle_time_s = 0.0;
  options.plots = false;
  std::ostringstream log;
  const CompareResult result = writeComparison(options, log);
  EXPECT_EQ(result.differing_keys, std::vector<std::string>{"codec.kind"});
  ASSERT_EQ(result.runs.size(), 2u);
  EXPECT_FALSE(result.runs[0].metrics.empty());
  EXPECT_EQ(result.runs[0].metrics.size(), result.runs[1].metrics.size());
  const std::string md = readFile(options.out_path);
  EXPECT_EQ(md, result.markdown);
  EXPECT_NE(md.find("`" + a + "`"), std::string::npos);
  EXPECT_NE(md.find("`" + b + "`"), std::string::npos);
  EXPECT_NE(md.find("| `codec.kind` | `nn` | `chebyshev` |"), std::string::npos) << md;
  // The same logs give the same numbers: no metric row is marked.
  EXPECT_EQ(md.find("| **"), std::string::npos) << md;
  // Every metric of metrics.json has a row.
  for (const auto& [key, value] : result.runs[0].metrics) {
    EXPECT_NE(md.find("| " + key + " |"), std::string::npos) << key;
  }
}

// The overlaid trajectories and separation: two PNGs beside compare.md, linked from it, and the
// series they were drawn from (the report's own analysis) written per run.
TEST(CompareTest, OverlaidFiguresWhenMatplotlibIsThere) {
  if (!pythonHasMatplotlib("/usr/bin/python3")) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  }
  CompareOptions options;
  options.runs = {syntheticRunDirectory("compare_fig_a", CodecKind::kRaw),
                  syntheticRunDirectory("compare_fig_b", CodecKind::kNeuralNetwork)};
  const std::string out_dir = dnmpc::testing::freshDirectory("compare_fig_out");
  options.out_path = out_dir + "/ab.md";
  std::ostringstream log;
  const CompareResult result = writeComparison(options, log);
  ASSERT_EQ(result.figures.size(), 2u) << result.plot_note << log.str();
  EXPECT_EQ(result.exit_code, 0);
  for (const char* name : {"compare_trajectories.png", "compare_separation.png"}) {
    const fs::path path = fs::path(out_dir) / "ab_figures" / name;
    ASSERT_TRUE(fs::is_regular_file(path)) << path;
    EXPECT_GT(fs::file_size(path), 1000u) << path;
    EXPECT_NE(result.markdown.find(std::string("](ab_figures/") + name + ")"), std::string::npos)
        << result.markdown;
  }
  EXPECT_TRUE(fs::is_regular_file(out_dir + "/ab_data/series_A.csv"));
  EXPECT_TRUE(fs::is_regular_file(out_dir + "/ab_data/series_B.csv"));
}

TEST(CompareTest, FlattenYamlNamesEveryScalarByItsPath) {
  const auto flat = flattenYaml("a: {b: 1, c: [x, {d: 2}]}\ne: text\n");
  EXPECT_EQ(flat, (std::map<std::string, std::string>{
                      {"a.b", "1"}, {"a.c[0]", "x"}, {"a.c[1].d", "2"}, {"e", "text"}}));
}

TEST(CompareTest, ExecutableRefusesWhatIsNotARunAndNamesTheMissingFile) {
  const std::string run = syntheticRunDirectory("compare_run");
  const std::string empty = dnmpc::testing::freshDirectory("compare_empty");
  const std::string out = dnmpc::testing::freshDirectory("compare_exe") + "/c.md";
  std::string output;
  EXPECT_EQ(runReportExecutable("--compare " + run + " " + empty + " --out " + out, &output), 2);
  EXPECT_NE(output.find(empty + "/scenario.yaml: missing"), std::string::npos) << output;
  // A scenario but no logs: the missing log is named.
  fs::copy_file(run + "/scenario.yaml", empty + "/scenario.yaml");
  output.clear();
  EXPECT_EQ(runReportExecutable("--compare " + run + " " + empty + " --out " + out, &output), 2);
  EXPECT_NE(output.find(empty + "/trajectories.csv"), std::string::npos) << output;
  output.clear();
  EXPECT_EQ(runReportExecutable("--compare " + run + " --out " + out, &output), 2);
  EXPECT_NE(output.find("at least two run directories"), std::string::npos) << output;
  output.clear();
  EXPECT_EQ(runReportExecutable(run + " " + run, &output), 2);
  EXPECT_NE(output.find("several only with --compare"), std::string::npos) << output;
  output.clear();
  EXPECT_EQ(
      runReportExecutable("--compare " + run + " " + run + " --no-plots --out " + out, &output), 0)
      << output;
  EXPECT_NE(readFile(out).find("agree in every key"), std::string::npos);
}

}  // namespace
}  // namespace dnmpc::report
