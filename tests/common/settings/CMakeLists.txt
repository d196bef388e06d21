# Tests of the settings module: semantic validation (pure) and the YAML adapter.
dnmpc_add_test(scenario_validation_test
  SOURCES scenario_validation_test.cc
  LIBS dnmpc::settings)

dnmpc_add_test(scenario_yaml_test
  SOURCES scenario_yaml_test.cc
  LIBS dnmpc::settings_yaml)
# The shipped scenarios are read from the source tree (DNMPC_SOURCE_DIR under ctest).
target_compile_definitions(scenario_yaml_test
  PRIVATE DNMPC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

dnmpc_add_test(setting_names_test
  SOURCES setting_names_test.cc
  LIBS dnmpc::settings)

# scenarioKeys() against the writer, the validation and docs/scenario-format.md.
dnmpc_add_test(scenario_keys_test
  SOURCES scenario_keys_test.cc
  LIBS dnmpc::settings_yaml yaml-cpp)
