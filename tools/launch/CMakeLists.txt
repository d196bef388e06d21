add_executable(dnmpc-launch main.cc)
target_link_libraries(dnmpc-launch PRIVATE dnmpc::agent dnmpc::settings dnmpc::settings_yaml
                                           CLI11::CLI11 dnmpc_warnings)
