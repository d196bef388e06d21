# Run analysis (pure: Eigen, std): reading a run directory back, the run's metrics and the
# small-gain verification of Theorem T:SGC / Lemma 2.
add_library(dnmpc_analysis run_data.cc run_grid.cc small_gain.cc small_gain_cycles.cc run_metrics.cc
            real_time_timing.cc)
add_library(dnmpc::analysis ALIAS dnmpc_analysis)
target_include_directories(dnmpc_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_analysis
  PUBLIC dnmpc::core dnmpc::bus dnmpc::graph dnmpc::settings dnmpc::rundir Eigen3::Eigen
  PRIVATE dnmpc::codec dnmpc::nmpc dnmpc::terminal dnmpc_warnings)
