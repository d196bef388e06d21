# tests of tools/
add_subdirectory(report)
add_subdirectory(record)
add_subdirectory(launch)
add_subdirectory(bench)
add_subdirectory(scenario)
add_subdirectory(fuzz)
add_subdirectory(keys)
add_subdirectory(profile)
add_subdirectory(monitor)

# The command-line convention (tools/cli/command_line.h, docs/cli.md) on every program.
set(dnmpc_programs dnmpc-agent dnmpc-launch dnmpc-record dnmpc-sim dnmpc-mission dnmpc-profile
    dnmpc-report dnmpc-bench dnmpc-experiment dnmpc-scenario dnmpc-keys dnmpc-driver-example
    dnmpc-monitor)
dnmpc_add_test(cli_convention_test
  SOURCES cli/cli_convention_test.cc
  LIBS dnmpc::cli)
target_compile_definitions(cli_convention_test PRIVATE
  DNMPC_BIN_DIR="$<TARGET_FILE_DIR:dnmpc-agent>"
  DNMPC_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_convention_test ${dnmpc_programs})

# The pages of docs/ generated from the code are current.
add_subdirectory(docs)
