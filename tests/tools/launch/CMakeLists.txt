# The daemons' protocol rules (no DDS), then the multi-process scenario tests: real Fast DDS on
# loopback, a random test domain and a partition per run, asserted on the recorded run
# directories. They start several CPU-heavy processes each: RUN_SERIAL, generous TIMEOUT.
dnmpc_add_test(daemon_protocol_test
  SOURCES daemon_protocol_test.cc
  LIBS dnmpc::agent_daemon)

add_executable(multi_process_test multi_process_test.cc plain_dds_intruder.cc plain_dds_driver.cc
               plain_dds_loopback.cc)
target_link_libraries(multi_process_test PRIVATE dnmpc::launch dnmpc::keys dnmpc::agent dnmpc::agent_daemon dnmpc::analysis dnmpc::settings_yaml
                                                 dnmpc::scenario_generator
                                                 dnmpc::idl fastrtps
                                                 GTest::gtest GTest::gtest_main dnmpc_warnings)
set_target_properties(multi_process_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(multi_process_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DNMPC_AGENT_PATH="$<TARGET_FILE:dnmpc-agent>"
  DNMPC_RECORD_PATH="$<TARGET_FILE:dnmpc-record>"
  DNMPC_LAUNCH_PATH="$<TARGET_FILE:dnmpc-launch>"
  DNMPC_SIM_PATH="$<TARGET_FILE:dnmpc-sim>"
  DNMPC_MISSION_PATH="$<TARGET_FILE:dnmpc-mission>"
  DNMPC_DRIVER_EXAMPLE_PATH="$<TARGET_FILE:dnmpc-driver-example>")
add_dependencies(multi_process_test dnmpc-agent dnmpc-record dnmpc-launch dnmpc-sim dnmpc-mission
                 dnmpc-driver-example)
gtest_discover_tests(multi_process_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "DNMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" RUN_SERIAL TRUE TIMEOUT 600)

# The outsider as a program, for stress_starts.sh (not a test itself).
add_executable(dds_intruder dds_intruder_main.cc plain_dds_intruder.cc plain_dds_loopback.cc)
target_link_libraries(dds_intruder PRIVATE dnmpc::idl fastrtps CLI11::CLI11 dnmpc_warnings)
target_include_directories(dds_intruder PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(dds_intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# The launcher's real-time solve budget for agents sharing the host's cores (no process started).
dnmpc_add_test(multi_process_run_test
  SOURCES multi_process_run_test.cc
  LIBS dnmpc::launch)

# Run directories named after the scenario, and dnmpc-launch without --out (in-process, short).
dnmpc_add_test(run_directory_test
  SOURCES run_directory_test.cc
  LIBS dnmpc::launch)
target_compile_definitions(run_directory_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DNMPC_LAUNCH_PATH="$<TARGET_FILE:dnmpc-launch>")
target_include_directories(run_directory_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(run_directory_test dnmpc-launch)
