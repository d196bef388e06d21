# Real Fast DDS on loopback, inside each test process (a domain and partition per process).
dnmpc_add_test(dds_conversions_test SOURCES conversions_test.cc LIBS dnmpc::dds)
dnmpc_add_test(dds_participant_test SOURCES participant_test.cc LIBS dnmpc::dds)
dnmpc_add_test(dds_endpoints_test SOURCES endpoints_test.cc LIBS dnmpc::dds)
dnmpc_add_test(dds_sender_filter_test SOURCES sender_filter_test.cc LIBS dnmpc::dds)
dnmpc_add_test(dds_trajectory_bus_test SOURCES dds_trajectory_bus_test.cc LIBS dnmpc::dds)
foreach(test_target dds_conversions_test dds_participant_test dds_endpoints_test
        dds_trajectory_bus_test)
  target_compile_definitions(${test_target} PRIVATE
    DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
endforeach()

# The peer process of the two-process tests (not a test itself).
add_executable(dds_discovery_peer dds_discovery_peer.cc)
target_link_libraries(dds_discovery_peer PRIVATE dnmpc::dds dnmpc_warnings)
set_target_properties(dds_discovery_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
dnmpc_add_test(dds_two_process_test SOURCES two_process_test.cc LIBS dnmpc::dds)
target_compile_definitions(dds_two_process_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DNMPC_DDS_PEER_PATH="$<TARGET_FILE:dds_discovery_peer>")
add_dependencies(dds_two_process_test dds_discovery_peer)
