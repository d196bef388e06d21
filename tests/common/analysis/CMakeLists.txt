# Tests of the analysis module: run-directory reading, metrics on synthetic runs with
# hand-computed values, the small-gain check on hand-computed cases (pure, fast) and the metrics
# of a real 2 s closed loop (Ipopt, a few seconds).
dnmpc_add_test(analysis_test
  SOURCES run_data_test.cc run_metrics_test.cc small_gain_test.cc small_gain_cycles_test.cc
          real_time_timing_test.cc
  LIBS dnmpc::analysis dnmpc::rundir dnmpc::graph dnmpc::terminal)

dnmpc_add_test(analysis_closed_loop_test
  SOURCES run_metrics_closed_loop_test.cc
  LIBS dnmpc::analysis dnmpc::agent dnmpc::settings_yaml)
target_compile_definitions(analysis_closed_loop_test
  PRIVATE DNMPC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
