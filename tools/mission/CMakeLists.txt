# dnmpc-mission: a new mission for a running fleet.
add_executable(dnmpc-mission main.cc)
target_link_libraries(dnmpc-mission PRIVATE dnmpc::cli dnmpc::agent_daemon dnmpc::dds dnmpc::settings
                                            dnmpc::settings_yaml CLI11::CLI11 dnmpc_warnings)
