# Tests of dnmpc-report: metrics.json keys and values on a synthetic run directory, behaviour
# without matplotlib, figures when /usr/bin/python3 has it, and the executable's error messages.
dnmpc_add_test(report_test
  SOURCES report_test.cc
  LIBS dnmpc::report dnmpc::rundir dnmpc::settings_yaml)
target_compile_definitions(report_test
  PRIVATE DNMPC_REPORT_EXECUTABLE="$<TARGET_FILE:dnmpc-report>")
add_dependencies(report_test dnmpc-report)
