// dnmpc-bench: benchmarks of the core, one subcommand each (codec, nmpc, collision, frame,
// kkt-capture, ldlt-order, model-crossing).
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>
#include <string>

#include "common/settings/scenario_error.h"
#include "tools/bench/codec_benchmark.h"
#include "tools/bench/collision_benchmark.h"
#include "tools/bench/frame_benchmark.h"
#include "tools/bench/kkt_capture.h"
#include "tools/bench/ldlt_order_benchmark.h"
#include "tools/bench/model_crossing_benchmark.h"
#include "tools/bench/nmpc_benchmark.h"
#include "tools/cli/command_line.h"
#include "tools/scenario/scenario_generator.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-bench: benchmarks of the dnmpc core"};
  app.require_subcommand(1);
  dnmpc::bench::CodecBenchmarkOptions codec_options;
  CLI::App* codec_command = dnmpc::bench::addCodecBenchmarkCommand(&app, &codec_options);
  dnmpc::bench::NmpcBenchmarkOptions nmpc_options;
  CLI::App* nmpc_command = dnmpc::bench::addNmpcBenchmarkCommand(&app, &nmpc_options);
  dnmpc::bench::CollisionBenchmarkOptions collision_options;
  CLI::App* collision_command =
      dnmpc::bench::addCollisionBenchmarkCommand(&app, &collision_options);
  dnmpc::bench::FrameBenchmarkOptions frame_options;
  CLI::App* frame_command = dnmpc::bench::addFrameBenchmarkCommand(&app, &frame_options);
  dnmpc::bench::KktCaptureOptions kkt_options;
  CLI::App* kkt_command = dnmpc::bench::addKktCaptureCommand(&app, &kkt_options);
  dnmpc::bench::LdltOrderBenchmarkOptions order_options;
  CLI::App* order_command = dnmpc::bench::addLdltOrderBenchmarkCommand(&app, &order_options);
  dnmpc::bench::ModelCrossingOptions model_crossing_options;
  CLI::App* model_crossing_command =
      dnmpc::bench::addModelCrossingCommand(&app, &model_crossing_options);

  dnmpc::cli::applyConvention(
      app, "dnmpc-bench",
      {"the benchmark ran and its results were written",
       "a run of the benchmark failed (a collision run that failed included), or its output "
       "could not be written",
       "command line, or a scenario or flag value it cannot use", "", ""});
  // CLI11 would report an unknown subcommand as an unexpected argument; say what it is.
  if (argc >= 2 && argv[1][0] != '-') {
    const std::string name = argv[1];
    bool known = false;
    std::string names;
    for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || command->get_name() == name;
      names += (names.empty() ? "" : ", ") + command->get_name();
    }
    if (!known) {
      std::cerr << "dnmpc-bench: unknown subcommand \"" << name << "\"; expected one of: " << names
                << " (see dnmpc-bench --help)\n";
      return 2;
    }
  }
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  try {
    if (model_crossing_command->parsed()) {
      return dnmpc::bench::runModelCrossing(model_crossing_options, std::cout, std::cerr);
    }
    if (codec_command->parsed()) {
      return dnmpc::bench::runCodecBenchmark(codec_options, std::cout, std::cerr);
    }
    if (nmpc_command->parsed()) {
      return dnmpc::bench::runNmpcBenchmark(nmpc_options, std::cout, std::cerr);
    }
    if (collision_command->parsed()) {
      return dnmpc::bench::runCollisionBenchmark(collision_options, std::cout, std::cerr);
    }
    if (frame_command->parsed()) {
      return dnmpc::bench::runFrameBenchmark(frame_options, std::cout, std::cerr);
    }
    if (kkt_command->parsed()) {
      return dnmpc::bench::runKktCapture(kkt_options, std::cout, std::cerr);
    }
    if (order_command->parsed()) {
      return dnmpc::bench::runLdltOrderBenchmark(order_options, std::cout, std::cerr);
    }
  } catch (const dnmpc::scenario::ScenarioGeneratorError& error) {
    std::cerr << "dnmpc-bench: " << error.what() << "\n";
    return 2;  // a flag value the generator cannot use (e.g. too many agents for the radius)
  } catch (const dnmpc::ScenarioError& error) {
    std::cerr << "dnmpc-bench: bad scenario: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-bench: " << error.what() << "\n";
    return 1;
  }
  return 2;
}
