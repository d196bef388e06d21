# Child processes (also for dnmpc-report's and the experiments' plotting scripts).
add_library(dnmpc_child_process STATIC child_process.cc)
add_library(dnmpc::child_process ALIAS dnmpc_child_process)
target_include_directories(dnmpc_child_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_child_process PRIVATE dnmpc_warnings)

# The multi-process run (also used by the multi-process tests).
add_library(dnmpc_launch STATIC multi_process_run.cc run_directory.cc)
add_library(dnmpc::launch ALIAS dnmpc_launch)
target_include_directories(dnmpc_launch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_launch
  PUBLIC dnmpc::settings dnmpc::dds dnmpc::child_process dnmpc::rundir
  PRIVATE dnmpc::agent_daemon dnmpc::keys dnmpc::profile dnmpc_warnings)

add_executable(dnmpc-launch main.cc)
target_link_libraries(dnmpc-launch PRIVATE dnmpc::cli dnmpc::agent dnmpc::launch dnmpc::settings
                                           dnmpc::settings_yaml CLI11::CLI11 dnmpc_warnings)
# dnmpc-launch runs the daemon and the recorder from its own directory.
add_dependencies(dnmpc-launch dnmpc-agent dnmpc-record)
