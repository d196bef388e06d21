# dnmpc-bench nmpc as a user runs it: a short closed loop with each linear solver, the JSON it
# writes, and the rejection of a bad option value.
dnmpc_add_test(bench_test SOURCES bench_test.cc)
target_compile_definitions(bench_test PRIVATE DNMPC_BENCH_EXECUTABLE="$<TARGET_FILE:dnmpc-bench>")
add_dependencies(bench_test dnmpc-bench)

# dnmpc-bench collision: the per-run score on hand-made report series, then the program's JSON
# (serial and with forked workers) and its refusal of bad flag values.
dnmpc_add_test(collision_benchmark_test
  SOURCES collision_benchmark_test.cc
  LIBS dnmpc::bench_collision dnmpc::settings_yaml nlohmann_json::nlohmann_json)
target_compile_definitions(collision_benchmark_test
  PRIVATE DNMPC_BENCH_EXECUTABLE="$<TARGET_FILE:dnmpc-bench>")
add_dependencies(collision_benchmark_test dnmpc-bench)
