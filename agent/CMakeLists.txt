# The agent's logic (shared by the in-process closed loop and the DDS daemon).
add_library(dnmpc_agent delay_model.cc delay_inbox.cc agent_core.cc agent_stepper.cc closed_loop.cc
            vehicle_simulator.cc plan_signature.cc)
add_library(dnmpc::agent ALIAS dnmpc_agent)
target_include_directories(dnmpc_agent PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_agent
  PUBLIC dnmpc::nmpc dnmpc::ipopt dnmpc::codec dnmpc::graph dnmpc::bus dnmpc::settings
         dnmpc::terminal dnmpc::rundir
  PRIVATE dnmpc::settings_yaml dnmpc_warnings)

# Plan signatures over OpenSSL (the daemon with a keystore).
find_package(OpenSSL REQUIRED)
add_library(dnmpc_plan_crypto openssl_plan_signature.cc)
add_library(dnmpc::plan_crypto ALIAS dnmpc_plan_crypto)
target_include_directories(dnmpc_plan_crypto PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_plan_crypto
  PUBLIC dnmpc::agent
  PRIVATE dnmpc::dds OpenSSL::Crypto dnmpc_warnings)

# The DDS daemon (dnmpc-agent) and the vehicles of dnmpc-sim: protocol rules and the simulated
# vehicles without DDS, then the daemon over common/dds.
add_library(dnmpc_agent_daemon daemon_protocol.cc simulated_vehicles.cc agent_daemon.cc)
add_library(dnmpc::agent_daemon ALIAS dnmpc_agent_daemon)
target_include_directories(dnmpc_agent_daemon PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_agent_daemon
  PUBLIC dnmpc::agent dnmpc::dds dnmpc::settings
  PRIVATE dnmpc::plan_crypto dnmpc_warnings)

add_executable(dnmpc-agent main.cc)
target_link_libraries(dnmpc-agent PRIVATE dnmpc::cli dnmpc::agent_daemon dnmpc::settings_yaml CLI11::CLI11
                                          dnmpc_warnings)
# Exported symbols name the frames of a crash's backtrace (common/core/crash_report.h).
set_target_properties(dnmpc-agent PROPERTIES ENABLE_EXPORTS ON)
