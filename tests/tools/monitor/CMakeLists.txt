# dnmpc-monitor (tools/monitor): its pure core (no DDS, no HTTP), its web server on 127.0.0.1,
# and the program against real fleets over Fast DDS on loopback with the page in headless
# Chromium (multi-process: RUN_SERIAL, like tests/tools/launch).
dnmpc_add_test(monitor_core_test
  SOURCES fleet_view_test.cc terminal_view_test.cc snapshot_json_test.cc run_replay_test.cc
  LIBS dnmpc::monitor_core dnmpc::agent dnmpc::settings_yaml nlohmann_json::nlohmann_json)
target_compile_definitions(monitor_core_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")

dnmpc_add_test(web_server_test
  SOURCES web_server_test.cc
  LIBS dnmpc::monitor PkgConfig::CPP_HTTPLIB)

add_executable(monitor_test monitor_test.cc)
target_link_libraries(monitor_test PRIVATE dnmpc::child_process dnmpc::agent dnmpc::settings_yaml fastrtps
                                           GTest::gtest GTest::gtest_main dnmpc_warnings)
target_include_directories(monitor_test PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(monitor_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(monitor_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DNMPC_MONITOR_PATH="$<TARGET_FILE:dnmpc-monitor>"
  DNMPC_LAUNCH_PATH="$<TARGET_FILE:dnmpc-launch>")
add_dependencies(monitor_test dnmpc-monitor dnmpc-launch)
gtest_discover_tests(monitor_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "DNMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" RUN_SERIAL TRUE TIMEOUT 300)
