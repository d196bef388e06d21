# Scenario generators (random crossings, formations) and dnmpc-scenario, which writes them.
add_library(dnmpc_scenario_generator STATIC scenario_generator.cc)
add_library(dnmpc::scenario_generator ALIAS dnmpc_scenario_generator)
target_include_directories(dnmpc_scenario_generator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_scenario_generator
  PUBLIC dnmpc::settings
  PRIVATE dnmpc::settings_yaml dnmpc::graph dnmpc_warnings)

add_executable(dnmpc-scenario main.cc)
target_link_libraries(dnmpc-scenario PRIVATE dnmpc::cli dnmpc::scenario_generator dnmpc::settings_yaml dnmpc::vehicle
                                             CLI11::CLI11 dnmpc_warnings)
