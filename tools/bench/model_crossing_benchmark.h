// `dnmpc-bench model-crossing --model NAME`: the vehicle-model layer and the term-list
// controller on generated crossings (common/nmpc/terms/crowd_flight.h: one process, each agent
// hears its neighbours' exact plans of the step before). For each agent count and seed: no pair
// inside R_min, every agent at its goal (and with --obstacles / --area, none inside an obstacle
// or outside the area); prints each run, the success rate, the closest
// approach and the solve-time percentiles, and a JSON object.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace dnmpc::bench {

struct ModelCrossingOptions {
  std::string model = "unicycle";
  std::vector<int> agents{4, 8, 12, 16, 20};
  int seeds = 16;                 // seeds first_seed .. first_seed + seeds - 1 per agent count
  unsigned first_seed = 1000;
  double min_separation_m = 0.5;  // R_min
  double margin_m = 0.1;          // the half-spaces keep R_min + margin
  double speed_mps = -1.0;        // < 0: 0.4 for 2D models, 1.0 for 3D
  double sample_time_s = 0.1;
  int horizon_steps = 20;
  std::string collision = "constraints";  // or "potential" (the paper's, J_0 = 1e5)
  int obstacles = 0;       // per crossing (randomObstacles), kept R_min + margin clear
  double obstacle_margin_m = 0.1;  // the plans keep this far outside the obstacles
  bool area = false;       // an operating area: the square (cube band) 1 m around the crossing
  std::string json_path;
};

CLI::App* addModelCrossingCommand(CLI::App* app, ModelCrossingOptions* options);
int runModelCrossing(const ModelCrossingOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dnmpc::bench
