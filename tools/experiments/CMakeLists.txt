# dnmpc-experiment: closed-loop experiments (filters, codecs, delays, wire) with tables and
# plots (plot_experiment.py under /usr/bin/python3).
add_library(dnmpc_experiments STATIC experiment_support.cc experiments.cc)
target_include_directories(dnmpc_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_experiments
  PUBLIC dnmpc::agent dnmpc::analysis dnmpc::settings
  PRIVATE dnmpc::report dnmpc::bench_codec dnmpc::codec dnmpc::settings_yaml dnmpc_warnings)

add_executable(dnmpc-experiment main.cc)
target_compile_definitions(dnmpc-experiment PRIVATE DNMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dnmpc-experiment PRIVATE dnmpc_experiments CLI11::CLI11 dnmpc_warnings)
