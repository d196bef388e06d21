#include "tools/bench/model_crossing_benchmark.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/analysis/run_metrics.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/nmpc/terms/crowd_flight.h"
#include "common/vehicle/vehicle_registry.h"
#include "common/world/route.h"

namespace dnmpc::bench {

CLI::App* addModelCrossingCommand(CLI::App* app, ModelCrossingOptions* options) {
  CLI::App* command = app->add_subcommand(
      "model-crossing",
      "generated crossings for any vehicle model with the term-list controller in one process: "
      "success rate (no pair inside R_min, every agent at its goal), closest approach, solve "
      "times");
  std::string models;
  for (const VehicleModelEntry& e : vehicleModels()) models += (models.empty() ? "" : ", ") + e.name;
  command->add_option("--model", options->model, "vehicle model: " + models)->capture_default_str();
  command->add_option("--agents", options->agents, "agent counts, one run per count and seed")
      ->check(CLI::Range(2, 200))
      ->capture_default_str();
  command->add_option("--seeds", options->seeds, "seeds per agent count")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  command->add_option("--first-seed", options->first_seed, "first seed")->capture_default_str();
  command->add_option("--min-separation-m", options->min_separation_m, "R_min, m")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--margin-m", options->margin_m, "the plans keep R_min + margin, m")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--speed-mps", options->speed_mps,
                      "cruise speed (default 0.4 m/s in 2D, 1.0 m/s in 3D)");
  command->add_option("--horizon-steps", options->horizon_steps, "N")
      ->check(CLI::Range(2, 200))
      ->capture_default_str();
  command->add_option("--collision", options->collision,
                      "constraints (half-spaces at R_min + margin) or potential (the paper's "
                      "(J + J_0)(1 + Phi) with R_min)")
      ->check(CLI::IsMember({"constraints", "potential"}))
      ->capture_default_str();
  command->add_option("--obstacles", options->obstacles,
                      "random obstacles per crossing (discs and convex polygons; prisms in 3D), "
                      "placed 2 (R_min + obstacle margin) clear of every start, goal and other obstacle")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  command->add_option("--obstacle-margin-m", options->obstacle_margin_m,
                      "the plans keep this far outside the obstacles and inside the area, m")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--area", options->area,
                    "an operating area: the square 1 m around the crossing's circle (3D: the "
                    "altitude band 0.5 m above the ground to 1 m above the sphere)");
  command->add_option("--json", options->json_path, "also write the JSON object here");
  return command;
}

namespace {

// The crossing's settings: a duration that lets the agents cross the circle and settle, and the
// collision mode's radius.
CrowdSettings crossingSettings(const ModelCrossingOptions& options, double radius_m,
                               double speed_mps) {
  CrowdSettings settings;
  settings.min_separation_m = options.min_separation_m;
  settings.cruise_speed_mps = speed_mps;
  settings.duration_s = 2.0 * radius_m / speed_mps + 30.0;
  settings.controller.horizon_steps = options.horizon_steps;
  if (options.collision == "potential") {
    settings.controller.potential_safety_radius_m = options.min_separation_m;
  } else {
    settings.controller.separation_radius_m = options.min_separation_m + options.margin_m;
  }
  // Neighbours whose plan can come near the own: within the two plans' reach, and 1 m more.
  settings.controller.separation_horizon_m =
      settings.controller.separation_radius_m +
      2.0 * speed_mps * options.horizon_steps * options.sample_time_s + 1.0;
  return settings;
}

// JSON has no infinity: null where no obstacle was near.
nlohmann::json jsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// The operating area of --area: the square 1 m outside the crossing's circle (3D: the band from
// 0.5 m above the ground to 1 m above the sphere around its centre at radius + 1 m).
OperatingArea crossingArea(double radius_m, bool three_d) {
  OperatingArea area;
  const double half = radius_m + 1.0;
  area.corners_m = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  if (three_d) {
    area.floor_m = 0.5;
    area.ceiling_m = 2.0 * radius_m + 2.0;
  }
  return area;
}

// Successes and the closest approach of a set of runs.
struct Tally {
  int runs = 0;
  int successes = 0;
  int inside_08 = 0;  // runs with a pair inside 0.8 R_min
  double closest_m = std::numeric_limits<double>::infinity();
  int runs_with_intrusions = 0;  // an agent inside an obstacle or outside the area
  double closest_obstacle_m = std::numeric_limits<double>::infinity();

  void add(const CrowdResult& r, bool success, double min_separation_m) {
    ++runs;
    successes += success ? 1 : 0;
    inside_08 += r.min_separation_m < 0.8 * min_separation_m ? 1 : 0;
    closest_m = std::min(closest_m, r.min_separation_m);
    runs_with_intrusions += r.obstacle_intrusions + r.area_exits > 0 ? 1 : 0;
    closest_obstacle_m = std::min(closest_obstacle_m, r.min_obstacle_distance_m);
  }
};

}  // namespace

int runModelCrossing(const ModelCrossingOptions& options, std::ostream& out, std::ostream& err) {
  const auto vehicle = makeVehicle(options.model, {}, options.sample_time_s);
  const bool three_d = vehicle->positionDimension() == 3;
  const double speed = options.speed_mps > 0.0 ? options.speed_mps : (three_d ? 1.0 : 0.4);
  const SolverFactory solver = [] { return std::make_unique<IpoptSolver>(IpoptSettings{}); };
  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json per_count = nlohmann::json::array();
  std::vector<double> solve_times;
  Tally all;
  int unplaced = 0;  // seeds whose obstacles could not be placed (--obstacles)
  out << "model " << options.model << ", " << options.collision << ", R_min "
      << options.min_separation_m << " m, speed " << speed << " m/s, N " << options.horizon_steps
      << "\n";
  if (options.obstacles > 0 || options.area) {
    out << "obstacles " << options.obstacles << " (margin " << options.obstacle_margin_m
        << " m)" << (options.area ? ", operating area" : "") << "\n";
  }
  out << "agents seed  closest_m arrived fallbacks closest_obstacle_m intrusions area_exits result\n";
  for (int agents : options.agents) {
    // The circle grows with the crowd so that the starts can be 3 R_min apart.
    const double radius =
        std::max(3.0, 3.0 * options.min_separation_m * agents / (three_d ? 6.0 : 1.5));
    Tally count;
    for (int s = 0; s < options.seeds; ++s) {
      const unsigned seed = options.first_seed + static_cast<unsigned>(s);
      const std::vector<CrowdAgent> crowd =
          randomCrossing(*vehicle, agents, radius, 3.0 * options.min_separation_m, seed);
      CrowdSettings settings = crossingSettings(options, radius, speed);
      // Two vehicles wide between obstacles, and as far from every start and goal.
      const double clearance = 2.0 * (options.min_separation_m + options.obstacle_margin_m);
      try {
        settings.controller.obstacles =
            randomObstacles(*vehicle, crowd, options.obstacles, radius, clearance, seed);
      } catch (const std::invalid_argument& error) {
        // This seed's crossing has no room for the obstacles: said and left out of the tally.
        ++unplaced;
        out << agents << " " << seed << " not run: " << error.what() << std::endl;
        runs.push_back({{"agents", agents}, {"seed", seed}, {"radius_m", radius},
                        {"not_run", error.what()}});
        continue;
      }
      settings.controller.obstacle_margin_m = options.obstacle_margin_m;
      if (options.area) settings.controller.area = crossingArea(radius, three_d);
      // Time for the longest route round the obstacles, as crossingSettings gives the diameter.
      double longest_m = 2.0 * radius;
      for (const CrowdAgent& a : crowd) {
        const std::vector<Eigen::Vector2d> route =
            routeAround(settings.controller.obstacles, vehicle->position(a.start).head<2>(),
                        a.goal.head<2>(), settings.route_clearance_m);
        double length = 0.0;
        for (std::size_t i = 1; i < route.size(); ++i) length += (route[i] - route[i - 1]).norm();
        longest_m = std::max(longest_m, length);
      }
      settings.duration_s += (longest_m - 2.0 * radius) / speed;
      const CrowdResult r = flyCrowd(*vehicle, crowd, settings, solver);
      const bool success = r.min_separation_m >= options.min_separation_m && r.arrived == agents &&
                           r.obstacle_intrusions == 0 && r.area_exits == 0;
      all.add(r, success, options.min_separation_m);
      count.add(r, success, options.min_separation_m);
      solve_times.insert(solve_times.end(), r.solve_times_s.begin(), r.solve_times_s.end());
      out << agents << " " << seed << " " << r.min_separation_m << " " << r.arrived << "/" << agents
          << " " << r.fallbacks << " " << r.min_obstacle_distance_m << " " << r.obstacle_intrusions
          << " " << r.area_exits << " " << (success ? "ok" : "FAIL") << std::endl;
      runs.push_back({{"agents", agents}, {"seed", seed}, {"radius_m", radius},
                      {"closest_m", r.min_separation_m}, {"arrived", r.arrived},
                      {"fallbacks", r.fallbacks}, {"max_input_violation", r.max_input_violation},
                      {"closest_obstacle_m", jsonNumber(r.min_obstacle_distance_m)},
                      {"obstacle_intrusions", r.obstacle_intrusions},
                      {"closest_area_boundary_m", jsonNumber(r.min_area_distance_m)},
                      {"area_exits", r.area_exits}, {"success", success}});
    }
    per_count.push_back({{"agents", agents}, {"runs", count.runs}, {"successes", count.successes},
                         {"closest_m", count.closest_m},
                         {"runs_with_intrusions", count.runs_with_intrusions},
                         {"closest_obstacle_m", jsonNumber(count.closest_obstacle_m)}});
  }
  for (const nlohmann::json& c : per_count) {
    out << c["agents"].get<int>() << " agents: " << c["successes"].get<int>() << "/"
        << c["runs"].get<int>() << ", closest " << c["closest_m"].get<double>() << " m\n";
  }
  const nlohmann::json summary{
      {"model", options.model}, {"collision", options.collision}, {"runs", all.runs},
      {"successes", all.successes},
      {"success_rate", all.runs > 0 ? static_cast<double>(all.successes) / all.runs : 0.0},
      {"runs_inside_0p8_rmin", all.inside_08}, {"closest_m", all.closest_m},
      {"obstacles", options.obstacles}, {"area", options.area},
      {"seeds_without_room_for_the_obstacles", unplaced},
      {"runs_with_intrusions", all.runs_with_intrusions},
      {"closest_obstacle_m", jsonNumber(all.closest_obstacle_m)},
      {"solve_ms_p50", 1e3 * quantile(solve_times, 0.5)},
      {"solve_ms_p99", 1e3 * quantile(solve_times, 0.99)},
      {"solve_ms_max", 1e3 * quantile(solve_times, 1.0)}, {"per_agent_count", per_count},
      {"per_run", runs}};
  out << "success " << all.successes << "/" << all.runs << ", closest " << all.closest_m
      << " m, runs inside 0.8 R_min " << all.inside_08;
  if (options.obstacles > 0 || options.area) {
    out << ", seeds without room for the obstacles (not run) " << unplaced
        << ", runs with an agent inside an obstacle or outside the area "
        << all.runs_with_intrusions << ", closest to an obstacle " << all.closest_obstacle_m << " m";
  }
  out << ", solve p50 "
      << summary["solve_ms_p50"].get<double>() << " ms, p99 " << summary["solve_ms_p99"].get<double>()
      << " ms\n";
  nlohmann::json printed = summary;
  printed.erase("per_run");
  printed.erase("per_agent_count");
  out << printed.dump() << "\n";
  if (!options.json_path.empty()) {
    std::ofstream file(options.json_path);
    file << summary.dump(2) << "\n";
    if (!file) {
      err << "dnmpc-bench model-crossing: cannot write " << options.json_path << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace dnmpc::bench
