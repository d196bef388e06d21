// dnmpc-experiment NAME [options]: the experiments of tools/experiments/experiments.h.
//   dnmpc-experiment filters --out DIR [--crossing-duration-s S] [--paper-duration-s S]
//   dnmpc-experiment codecs  --out DIR [--plans RUN_DIR] [--closed-loop-duration-s S]
//   dnmpc-experiment delays  --out DIR [--duration-s S] [--max-delay-steps 0,2,4,6,8,10]
//   dnmpc-experiment wire    --out DIR [--duration-s S]
//   dnmpc-experiment disturbances --out DIR [--duration-s S] [--gust-force-n 0.25,0.5,1,2]
//                    [--mass-factor 0.8,1.2,1.5,2] [--position-noise-m 0.05,0.1,0.2]
//                    [--disturbance-gains 0,0.5]
//   dnmpc-experiment latency --out DIR [--duration-s S] [--added-delay-ms 0,30,60,90]
//                    [--gust-force-n G] (real time: each case takes its duration in wall time)
// Exit codes (the footer of --help, docs/cli.md): 0 done, 1 a failed run, 2 bad command line or
// bad input (a scenario, a list value); messages on stderr.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/settings/scenario_error.h"
#include "tools/cli/command_line.h"
#include "tools/experiments/experiments.h"

#ifndef DNMPC_SOURCE_DIR
#define DNMPC_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  using namespace dnmpc::experiments;
  using dnmpc::CodecKind;
  using dnmpc::FilterKind;
  CLI::App app{"dnmpc-experiment: closed-loop experiments with tables (markdown, CSV) and plots"};
  app.require_subcommand(1);
  ExperimentContext context;
  context.log = &std::cerr;
  context.out = &std::cout;
  context.source_directory = DNMPC_SOURCE_DIR;
  if (const char* env = std::getenv("DNMPC_SOURCE_DIR")) context.source_directory = env;
  std::string out_directory = "runs/experiments";  // runs/ is ignored by git
  bool no_plots = false;
  app.add_option("--out", out_directory, "output directory (a subdirectory per experiment)")
      ->capture_default_str();
  app.add_option("--source-dir", context.source_directory,
                 "source tree: default scenario paths and the plotting script (default: "
                 "$DNMPC_SOURCE_DIR, else the tree this was built from)");
  app.add_option("--python", context.python, "python with matplotlib")->capture_default_str();
  app.add_flag("--no-plots", no_plots, "tables only");
  app.add_flag("--quiet", context.quiet, "no progress lines");
  app.add_option("--settle-time-s", context.metrics.settle_time_s,
                 "formation error ignores t below this")
      ->capture_default_str();

  FiltersOptions filters;
  CLI::App* filters_app = app.add_subcommand(
      "filters", "spatial vs average vs forgetting filter: separation and when repulsion starts");
  filters_app->add_option("--crossing", filters.crossing_scenario, "crossing scenario")
      ->capture_default_str();
  filters_app->add_option("--paper", filters.paper_scenario, "formation scenario")
      ->capture_default_str();
  filters_app->add_option("--crossing-duration-s", filters.crossing_duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  filters_app->add_option("--paper-duration-s", filters.paper_duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  filters_app
      ->add_option("--evasion-threshold-m", filters.evasion_threshold_m,
                   "deviation from the own goal that counts as evading")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::string filter_list = "spatial,average,forgetting,off";
  filters_app->add_option("--filters", filter_list, "collision.filter values; off: no potential")
      ->capture_default_str();

  CodecsOptions codecs;
  std::string nn_sizes = "2,4,6,8,10", chebyshev_sizes = "4,6,8,10,12,14,16,18,20";
  std::string closed_loop_codecs = "nn,chebyshev,raw";
  CLI::App* codecs_app = app.add_subcommand(
      "codecs", "rate-distortion on recorded plans and the closed-loop effect of each codec");
  codecs_app->add_option("--scenario", codecs.scenario)->capture_default_str();
  codecs_app->add_option("--plans", codecs.plans_directory,
                         "run directory with plans.csv (default: record one)");
  codecs_app->add_option("--record-duration-s", codecs.record_duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  codecs_app->add_option("--max-plans-per-agent", codecs.max_plans_per_agent)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  codecs_app->add_option("--nn-hidden", nn_sizes, "network sizes H")->capture_default_str();
  codecs_app->add_option("--chebyshev", chebyshev_sizes, "coefficients per state K")
      ->capture_default_str();
  codecs_app->add_option("--closed-loop-duration-s", codecs.closed_loop_duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  codecs_app->add_option("--closed-loop", closed_loop_codecs, "codec kinds run in closed loop")
      ->capture_default_str();

  DelaysOptions delays;
  std::string delay_steps = "0,2,4,6,8,10";
  CLI::App* delays_app =
      app.add_subcommand("delays", "maximum delay from 0 to 10 T: formation, separation, drops");
  delays_app->add_option("--scenario", delays.scenario)->capture_default_str();
  delays_app->add_option("--duration-s", delays.duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  delays_app->add_option("--max-delay-steps", delay_steps, "maximum delays in units of T")
      ->capture_default_str();
  delays_app
      ->add_option("--loss-threshold-s", delays.loss_threshold_s,
                   "override delay.loss_threshold_s (< 0: the scenario's)")
      ->capture_default_str();

  WireOptions wire;
  std::string wire_codecs = "nn,chebyshev,raw";
  CLI::App* wire_app = app.add_subcommand("wire", "bytes per packet of each codec against raw");
  wire_app->add_option("--scenario", wire.scenario)->capture_default_str();
  wire_app->add_option("--duration-s", wire.duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  wire_app->add_option("--codecs", wire_codecs, "codec kinds run in closed loop")
      ->capture_default_str();

  DisturbancesOptions disturbances;
  std::string gusts = "0.25,0.5,1,2";
  std::string masses = "0.8,1.2,1.5,2";
  std::string noises = "0.05,0.1,0.2";
  CLI::App* disturbances_app = app.add_subcommand(
      "disturbances", "the plant off the model: gusts, mass mismatch, sensor noise");
  disturbances_app->add_option("--scenario", disturbances.scenario)->capture_default_str();
  disturbances_app->add_option("--duration-s", disturbances.duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  disturbances_app->add_option("--gust-force-n", gusts, "gust std. dev. per component [N]")
      ->capture_default_str();
  disturbances_app->add_option("--mass-factor", masses, "plant mass over the model's")
      ->capture_default_str();
  disturbances_app->add_option("--position-noise-m", noises, "sensor noise std. dev. [m]")
      ->capture_default_str();
  disturbances_app->add_option("--gust-period-s", disturbances.gust_period_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  disturbances_app->add_option("--seed", disturbances.seed)->capture_default_str();
  std::string gains = "0";
  disturbances_app
      ->add_option("--disturbance-gains", gains,
                   "estimation.disturbance_gain values; every case runs once per value")
      ->capture_default_str();

  LatencyOptions latency;
  std::string added_delays = "0,30,60,90";
  CLI::App* latency_app = app.add_subcommand(
      "latency",
      "real time with dnmpc-sim: a computing delay added to every step, latency compensation "
      "off and on (each case runs for its duration in wall time)");
  latency_app->add_option("--scenario", latency.scenario)->capture_default_str();
  latency_app->add_option("--duration-s", latency.duration_s)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  latency_app->add_option("--added-delay-ms", added_delays,
                          "computing delays added after each solve [ms]")
      ->capture_default_str();
  latency_app->add_option("--gust-force-n", latency.gust_force_n,
                          "gust std. dev. per component in every run [N]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  latency_app->add_option("--seed", latency.seed)->capture_default_str();

  dnmpc::cli::applyConvention(
      app, "dnmpc-experiment",
      {"the experiment ran and its tables (and plots) were written",
       "a run of the experiment failed, or a file could not be written",
       "command line or bad input (a scenario, a value of a list option)", "", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  context.plots = !no_plots;
  try {
    const CLI::App* chosen = app.get_subcommands().front();
    context.out_directory = out_directory + "/" + chosen->get_name();
    std::filesystem::create_directories(context.out_directory);
    if (filters_app->parsed()) {
      filters.filters.clear();
      for (const std::string& name : parseNameList(filter_list)) {
        if (name == "off") {
          filters.filters.push_back(std::nullopt);
        } else {
          const std::optional<FilterKind> kind = dnmpc::settingFromName<FilterKind>(name);
          if (!kind) {
            throw std::invalid_argument("--filters: unknown value '" + name +
                                        "'; expected one of " +
                                        dnmpc::settingNameList<FilterKind>() + ", off");
          }
          filters.filters.push_back(*kind);
        }
      }
      if (filters.filters.empty()) throw std::invalid_argument("--filters: expected at least one");
      return runFiltersExperiment(context, filters);
    }
    if (codecs_app->parsed()) {
      codecs.nn_hidden = parseNumberList(nn_sizes, "--nn-hidden");
      codecs.chebyshev_coefficients = parseNumberList(chebyshev_sizes, "--chebyshev");
      codecs.closed_loop_codecs = parseSettingList<CodecKind>(closed_loop_codecs, "--closed-loop");
      return runCodecsExperiment(context, codecs);
    }
    if (delays_app->parsed()) {
      delays.max_delay_steps = parseNumberList(delay_steps, "--max-delay-steps");
      return runDelaysExperiment(context, delays);
    }
    if (disturbances_app->parsed()) {
      disturbances.gust_force_n = parseNumberList(gusts, "--gust-force-n");
      disturbances.mass_factor = parseNumberList(masses, "--mass-factor");
      disturbances.position_noise_m = parseNumberList(noises, "--position-noise-m");
      disturbances.disturbance_gains = parseNumberList(gains, "--disturbance-gains");
      return runDisturbancesExperiment(context, disturbances);
    }
    if (latency_app->parsed()) {
      latency.added_delay_ms = parseNumberList(added_delays, "--added-delay-ms");
      return runLatencyExperiment(context, latency);
    }
    if (wire_app->parsed()) {
      wire.codecs = parseSettingList<CodecKind>(wire_codecs, "--codecs");
      return runWireExperiment(context, wire);
    }
  } catch (const dnmpc::ScenarioError& e) {
    std::cerr << "dnmpc-experiment: bad scenario: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "dnmpc-experiment: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dnmpc-experiment: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
