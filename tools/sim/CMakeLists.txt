# dnmpc-sim: the vehicles behind the vehicle interface, as their own process.
add_library(dnmpc_sim STATIC simulator.cc)
add_library(dnmpc::sim ALIAS dnmpc_sim)
target_include_directories(dnmpc_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_sim
  PUBLIC dnmpc::dds dnmpc::settings
  PRIVATE dnmpc::agent_daemon dnmpc::rundir dnmpc_warnings)

add_executable(dnmpc-sim main.cc)
target_link_libraries(dnmpc-sim PRIVATE dnmpc::cli dnmpc::sim dnmpc::agent_daemon dnmpc::settings_yaml
                                        CLI11::CLI11 dnmpc_warnings)
# Exported symbols name the frames of a crash's backtrace (common/core/crash_report.h).
set_target_properties(dnmpc-sim PROPERTIES ENABLE_EXPORTS ON)
