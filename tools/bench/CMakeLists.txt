# dnmpc-bench: one executable, one subcommand per benchmark (codec_benchmark.h: `codec`,
# nmpc_benchmark.h: `nmpc`, collision_benchmark.h: `collision`,
# frame_benchmark.h: `frame`, kkt_capture.h: `kkt-capture`, ldlt_order_benchmark.h: `ldlt-order`,
# model_crossing_benchmark.h: `model-crossing`).
add_library(dnmpc_bench_codec STATIC codec_benchmark.cc recorded_plans.cc synthetic_plans.cc)
add_library(dnmpc::bench_codec ALIAS dnmpc_bench_codec)
target_include_directories(dnmpc_bench_codec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_bench_codec
  PUBLIC dnmpc::codec dnmpc::core
  PRIVATE dnmpc::analysis CLI11::CLI11 nlohmann_json::nlohmann_json dnmpc_warnings)

# The collision success-rate benchmark over generated crossings (also linked by its test).
add_library(dnmpc_bench_collision STATIC collision_benchmark.cc)
add_library(dnmpc::bench_collision ALIAS dnmpc_bench_collision)
target_include_directories(dnmpc_bench_collision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_bench_collision
  PUBLIC dnmpc::bus dnmpc::settings CLI11::CLI11
  PRIVATE dnmpc::agent dnmpc::analysis dnmpc::scenario_generator dnmpc::settings_yaml
          nlohmann_json::nlohmann_json dnmpc_warnings)

# Direction dependence of a run (also linked by the frame-invariance test).
add_library(dnmpc_bench_frame STATIC frame_benchmark.cc)
add_library(dnmpc::bench_frame ALIAS dnmpc_bench_frame)
target_include_directories(dnmpc_bench_frame PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_bench_frame
  PUBLIC dnmpc::agent dnmpc::scenario_generator CLI11::CLI11
  PRIVATE dnmpc::settings_yaml dnmpc_warnings)

add_executable(dnmpc-bench main.cc nmpc_benchmark.cc kkt_capture.cc ldlt_order_benchmark.cc
  model_crossing_benchmark.cc)
target_link_libraries(dnmpc-bench PRIVATE dnmpc::cli dnmpc::bench_codec dnmpc::bench_collision
                                          dnmpc::ipopt dnmpc::linsolve dnmpc::nmpc_terms
                                          dnmpc::bench_frame dnmpc::agent
                                          dnmpc::analysis dnmpc::scenario_generator dnmpc::settings
                                          dnmpc::settings_yaml CLI11::CLI11
                                          nlohmann_json::nlohmann_json dnmpc_warnings)
