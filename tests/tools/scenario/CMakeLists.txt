# The scenario generators (every generated file loads, starts its agents R_min apart, depends on
# the seed alone) and dnmpc-scenario as a user runs it (files, comment line, flag errors).
dnmpc_add_test(scenario_generator_test
  SOURCES scenario_generator_test.cc
  LIBS dnmpc::scenario_generator dnmpc::settings_yaml dnmpc::graph)

dnmpc_add_test(scenario_cli_test
  SOURCES scenario_cli_test.cc
  LIBS dnmpc::settings_yaml)
target_compile_definitions(scenario_cli_test
  PRIVATE DNMPC_SCENARIO_EXECUTABLE="$<TARGET_FILE:dnmpc-scenario>")
add_dependencies(scenario_cli_test dnmpc-scenario)
