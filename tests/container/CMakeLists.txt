# The container recipe's entrypoint on separate hosts emulated by network namespaces (root),
# with faults injected by nftables. Several CPU-heavy processes: RUN_SERIAL, generous TIMEOUT.
add_executable(namespace_test namespace_test.cc)
target_link_libraries(namespace_test PRIVATE dnmpc::launch dnmpc::keys dnmpc::agent dnmpc::agent_daemon
                                             dnmpc::settings_yaml GTest::gtest GTest::gtest_main
                                             dnmpc_warnings)
set_target_properties(namespace_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(namespace_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DNMPC_AGENT_PATH="$<TARGET_FILE:dnmpc-agent>")
add_dependencies(namespace_test dnmpc-agent dnmpc-record dnmpc-profile)
gtest_discover_tests(namespace_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "DNMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" RUN_SERIAL TRUE TIMEOUT 600)
