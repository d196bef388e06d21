// Closed-loop plans recorded by a run: RUN_DIR/plans.csv with the header
//   stamp_s,agent,step,x_m,vx_mps,y_m,vy_mps,theta_rad,omega_radps
// one row per plan sample, step = 0..N_p, the rows of one plan consecutive.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "tools/bench/synthetic_plans.h"

namespace dnmpc::bench {

inline constexpr const char* kPlansCsvHeader =
    "stamp_s,agent,step,x_m,vx_mps,y_m,vy_mps,theta_rad,omega_radps";

// One sequence per agent, plans in file order, sample time sample_time_s (the file does not
// carry it). Throws std::invalid_argument naming the line and column of the first problem.
std::vector<PlanSequence> readRecordedPlans(std::istream& csv, double sample_time_s,
                                            const std::string& source_name = "plans.csv");
// Opens RUN_DIR/plans.csv; throws std::invalid_argument if it cannot be read.
std::vector<PlanSequence> readRecordedPlansFromRun(const std::string& run_directory,
                                                   double sample_time_s);

}  // namespace dnmpc::bench
