# dnmpc-bench nmpc as a user runs it: a short closed loop with each linear solver, the JSON it
# writes, and the rejection of a bad option value.
dnmpc_add_test(bench_test SOURCES bench_test.cc)
target_compile_definitions(bench_test PRIVATE DNMPC_BENCH_EXECUTABLE="$<TARGET_FILE:dnmpc-bench>")
add_dependencies(bench_test dnmpc-bench)
