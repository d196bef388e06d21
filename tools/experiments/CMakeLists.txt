# dnmpc-experiment: closed-loop experiments (filters, codecs, delays, wire, disturbances; latency
# as real-time multi-process runs) with tables and plots (plot_experiment.py under /usr/bin/python3).
add_library(dnmpc_experiments STATIC experiment_support.cc experiments.cc latency_experiment.cc)
target_include_directories(dnmpc_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_experiments
  PUBLIC dnmpc::agent dnmpc::analysis dnmpc::settings
  PRIVATE dnmpc::launch dnmpc::report dnmpc::bench_codec dnmpc::codec dnmpc::settings_yaml dnmpc_warnings)

add_executable(dnmpc-experiment main.cc)
target_compile_definitions(dnmpc-experiment PRIVATE DNMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dnmpc-experiment PRIVATE dnmpc::cli dnmpc_experiments CLI11::CLI11 dnmpc_warnings)
# latency runs the multi-process programs from its own directory.
add_dependencies(dnmpc-experiment dnmpc-agent dnmpc-record dnmpc-sim)
