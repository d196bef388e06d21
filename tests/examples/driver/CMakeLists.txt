# The driver template (examples/driver/) as a process: its command watchdog in real time, against
# the agent's side of the vehicle interface. A 5-agent run it flies: multi_process_test.
dnmpc_add_test(driver_template_test
  SOURCES driver_template_test.cc
  LIBS dnmpc::launch dnmpc::dds)
target_compile_definitions(driver_template_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DNMPC_DRIVER_EXAMPLE_PATH="$<TARGET_FILE:dnmpc-driver-example>")
target_include_directories(driver_template_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(driver_template_test dnmpc-driver-example)
