# Scenario settings: the plain structs, their enums' names and their semantic validation (pure:
# Eigen, std, the graph module and the packets' CodecKind from common/codec/encoded_trajectory.h),
# and the YAML adapter that maps files onto them.
add_library(dnmpc_settings setting_names.cc scenario_validation.cc scenario_graph.cc
                           scenario_keys.cc)
add_library(dnmpc::settings ALIAS dnmpc_settings)
target_include_directories(dnmpc_settings PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_settings
  PUBLIC dnmpc::core dnmpc::graph Eigen3::Eigen
  PRIVATE dnmpc_warnings)

add_library(dnmpc_settings_yaml scenario_yaml.cc)
add_library(dnmpc::settings_yaml ALIAS dnmpc_settings_yaml)
target_include_directories(dnmpc_settings_yaml PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_settings_yaml
  PUBLIC dnmpc::settings
  PRIVATE yaml-cpp dnmpc_warnings)
