// dnmpc-scenario: writes generated scenario files (tools/scenario/scenario_generator.h).
//   dnmpc-scenario random-crossing --agents N --radius-m R --seed S [--base FILE] [--out FILE]
//   dnmpc-scenario formation --agents N --shape wedge|line|grid --topology chain|k-nearest|all
//                            [--k K] --seed S [--spacing-m D] [--base FILE] [--out FILE]
//   dnmpc-scenario transform --base FILE [--rotate-deg D] [--mirror] [--out FILE]
// Exit codes (the footer of --help, docs/cli.md): 0 written, 1 the output could not be written,
// 2 a bad command line or base scenario (the message names the flag, the value and what was
// expected).
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

#include "common/settings/scenario_yaml.h"
#include "common/vehicle/vehicle_registry.h"
#include "tools/cli/command_line.h"
#include "tools/scenario/scenario_generator.h"

namespace {

using dnmpc::scenario::ScenarioGeneratorError;

// argv as a shell would read it back: arguments with anything but [A-Za-z0-9_./,:=+-] quoted.
std::string commandLine(int argc, char** argv) {
  std::string line = "dnmpc-scenario";
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    const bool plain = !argument.empty() &&
                       argument.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                  "0123456789_./,:=+-") == std::string::npos;
    if (plain) {
      line += " " + argument;
    } else {
      std::string quoted = "'";
      for (char c : argument) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
      line += " " + quoted + "'";
    }
  }
  return line;
}

// Validators that run on the text before CLI11 converts it, so that a value of the wrong type
// is reported as "--flag: value is not ...; expected ..." (CLI11 prefixes the flag).
CLI::Validator wholeNumber(const std::string& expected, bool allow_negative,
                           bool allow_beyond_int) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::size_t digits = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
        const bool whole = text.size() > digits &&
                           text.find_first_not_of("0123456789", digits) == std::string::npos;
        if (!whole || (!allow_negative && text[0] == '-')) {
          return text + " is not a whole number" + (allow_negative ? "" : " >= 0") +
                 "; expected " + expected;
        }
        errno = 0;
        const long long value = allow_beyond_int ? 0 : std::strtoll(text.c_str(), nullptr, 10);
        if (allow_beyond_int) std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE || value > std::numeric_limits<int>::max() ||
            value < std::numeric_limits<int>::min()) {
          return text + " is out of range; expected " + expected;
        }
        return {};
      },
      "");
}

CLI::Validator realNumber(const std::string& expected) {
  return CLI::Validator(
      [expected](std::string& text) -> std::string {
        std::size_t end = 0;
        try {
          std::stod(text, &end);
        } catch (const std::exception&) {
          end = 0;
        }
        if (text.empty() || end != text.size()) return text + " is not a number; expected " + expected;
        return {};
      },
      "");
}

dnmpc::ScenarioSettings loadBase(const std::string& path) {
  try {
    return dnmpc::loadScenarioFile(path);
  } catch (const std::exception& error) {
    throw ScenarioGeneratorError("--base", "--base " + path + ": " + error.what() +
                                               "; expected a scenario file the loader accepts");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-scenario: generate scenario files (random crossings, formations) and list "
               "the vehicle models"};
  app.require_subcommand(1);

  dnmpc::scenario::RandomCrossingOptions crossing;
  std::string crossing_base = "scenarios/crossing.yaml";
  std::string crossing_out;
  CLI::App* crossing_command = app.add_subcommand(
      "random-crossing",
      "N independent agents on a circle of radius R, each flying past the centre to its "
      "(jittered) antipode");
  const std::string agent_count = "a number of agents in [2, 1000]";
  const std::string seed = "a seed in [0, 2^64)";
  crossing_command->add_option("--agents", crossing.agents, "number of agents N (>= 2)")
      ->check(wholeNumber(agent_count, true, false))
      ->required();
  crossing_command->add_option("--radius-m", crossing.radius_m, "radius R of the start circle, m")
      ->check(realNumber("a radius in metres > 0"))
      ->required();
  crossing_command->add_option("--seed", crossing.seed, "seed of the rotation and the jitter")
      ->check(wholeNumber(seed, false, true))
      ->required();
  crossing_command
      ->add_option("--base", crossing_base,
                   "scenario that gives every section but the agents and the duration")
      ->capture_default_str();
  crossing_command->add_option("--out", crossing_out, "file to write (default: stdout)");
  crossing_command->add_option("--name", crossing.name,
                               "scenario name (default: random_crossing_n<N>_r<R>_s<S>)");

  dnmpc::scenario::FormationOptions formation;
  std::string shape;
  std::string topology;
  std::string formation_base = "scenarios/paper_weak.yaml";
  std::string formation_out;
  CLI::App* formation_command = app.add_subcommand(
      "formation", "a leader on the base's mission and N - 1 followers in a formation");
  formation_command->add_option("--agents", formation.agents, "number of agents N, leader included (>= 2)")
      ->check(wholeNumber(agent_count, true, false))
      ->required();
  formation_command->add_option("--shape", shape, "wedge, line or grid")->required();
  formation_command->add_option("--topology", topology, "chain, k-nearest or all")->required();
  CLI::Option* k_option = formation_command->add_option(
      "--k", formation.k, "k-nearest: how many agents ahead each follower hears")
      ->check(wholeNumber("a number of neighbours >= 1", true, false))
      ->capture_default_str();
  formation_command->add_option("--seed", formation.seed, "seed of the initial-state perturbation")
      ->check(wholeNumber(seed, false, true))
      ->required();
  formation_command->add_option("--spacing-m", formation.spacing_m,
                                "distance between neighbouring slots, m (>= 1.5 R_min; default "
                                "3 R_min)")
      ->check(realNumber("a spacing in metres >= 1.5 collision.safety_radius_m"));
  formation_command
      ->add_option("--base", formation_base,
                   "scenario that gives the mission and every section but the agents")
      ->capture_default_str();
  formation_command->add_option("--out", formation_out, "file to write (default: stdout)");
  formation_command->add_option("--name", formation.name,
                                "scenario name (default: formation_<shape>_<topology>_n<N>_s<S>)");

  dnmpc::scenario::TransformOptions transform;
  double rotate_deg = 0.0;
  std::string transform_base;
  std::string transform_out;
  CLI::App* transform_command = app.add_subcommand(
      "transform",
      "the base scenario moved rigidly: mirrored (y -> -y) and/or rotated about the origin, to "
      "check that a run does not depend on the compass direction");
  transform_command->add_option("--base", transform_base, "scenario to transform")->required();
  transform_command->add_option("--rotate-deg", rotate_deg,
                                "counter-clockwise rotation about the origin, degrees")
      ->check(realNumber("a finite angle in degrees"));
  transform_command->add_flag("--mirror", transform.mirror,
                              "mirror y -> -y before rotating (formation offsets too)");
  transform_command->add_option("--out", transform_out, "file to write (default: stdout)");
  transform_command->add_option("--name", transform.name,
                                "scenario name (default: <base name>_rot<D>[_mirror])");

  CLI::App* models_command = app.add_subcommand(
      "models",
      "every registered vehicle model (a scenario's vehicle.model) with its states, inputs, "
      "units and parameters (key [unit] = default, accepted range, meaning)");

  dnmpc::cli::applyConvention(
      app, "dnmpc-scenario",
      {"written", "the output could not be written",
       "command line or base scenario (the message names the flag, the value and what was "
       "expected)",
       "", ""});
  // CLI11 would report an unknown subcommand as an unexpected argument; say what it is.
  const std::string first = argc >= 2 ? argv[1] : "";
  if (!first.empty() && first[0] != '-' && first != crossing_command->get_name() &&
      first != formation_command->get_name() && first != transform_command->get_name() &&
      first != models_command->get_name()) {
    std::cerr << "dnmpc-scenario: unknown subcommand \"" << argv[1]
              << "\"; expected random-crossing, formation, transform or models (see "
                 "dnmpc-scenario --help)\n";
    return 2;
  }
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;

  if (models_command->parsed()) {
    std::cout << dnmpc::describeVehicleModels() << std::flush;
    return std::cout ? 0 : 1;
  }

  dnmpc::scenario::GeneratedScenario generated;
  std::string out_path;
  try {
    if (crossing_command->parsed()) {
      generated = dnmpc::scenario::randomCrossing(loadBase(crossing_base), crossing);
      out_path = crossing_out;
    } else if (transform_command->parsed()) {
      transform.rotation_rad = rotate_deg * 3.14159265358979323846 / 180.0;
      generated = dnmpc::scenario::transformScenario(loadBase(transform_base), transform);
      out_path = transform_out;
    } else {
      formation.shape = dnmpc::scenario::formationShapeFromName(shape);
      formation.topology = dnmpc::scenario::formationTopologyFromName(topology);
      if (k_option->count() > 0 && formation.topology != dnmpc::scenario::FormationTopology::kKNearest) {
        throw ScenarioGeneratorError("--k", "--k " + std::to_string(formation.k) +
                                                ": only used with --topology k-nearest, not " +
                                                topology);
      }
      generated = dnmpc::scenario::formation(loadBase(formation_base), formation);
      out_path = formation_out;
    }
  } catch (const ScenarioGeneratorError& error) {
    std::cerr << "dnmpc-scenario: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-scenario: " << error.what() << "\n";
    return 1;
  }
  for (const std::string& warning : generated.warnings) {
    std::cerr << "dnmpc-scenario: warning: " << warning << "\n";
  }

  const std::string text =
      dnmpc::scenario::scenarioFileText(generated.settings, commandLine(argc, argv));
  if (out_path.empty()) {
    std::cout << text << std::flush;
    return std::cout ? 0 : 1;
  }
  const std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
  std::error_code ignored;  // a failure shows as the file not opening
  if (!parent.empty()) std::filesystem::create_directories(parent, ignored);
  std::ofstream file(out_path);
  file << text;
  file.close();
  if (!file) {
    std::cerr << "dnmpc-scenario: cannot write " << out_path << "\n";
    return 1;
  }
  std::cout << "wrote " << out_path << ": " << generated.settings.name << ", "
            << generated.settings.agents.size() << " agents, "
            << dnmpc::scenario::minimumStartSeparation(generated.settings)
            << " m minimum start separation, " << generated.settings.duration_s << " s\n";
  return 0;
}
