# dnmpc-bench: one executable, one subcommand per benchmark (codec_benchmark.h: `codec`,
# nmpc_benchmark.h: `nmpc`).
add_library(dnmpc_bench_codec STATIC codec_benchmark.cc recorded_plans.cc synthetic_plans.cc)
add_library(dnmpc::bench_codec ALIAS dnmpc_bench_codec)
target_include_directories(dnmpc_bench_codec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_bench_codec
  PUBLIC dnmpc::codec dnmpc::core
  PRIVATE CLI11::CLI11 dnmpc_warnings)

add_executable(dnmpc-bench main.cc nmpc_benchmark.cc)
target_link_libraries(dnmpc-bench PRIVATE dnmpc::bench_codec dnmpc::agent dnmpc::settings
                                          dnmpc::settings_yaml CLI11::CLI11 dnmpc_warnings)
