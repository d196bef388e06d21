# The vehicle-model layer: the Vehicle interface, the shipped models and their registry.
add_library(dnmpc_vehicle
  vehicle_parameters.cc
  vehicle.cc
  hovercraft.cc
  unicycle.cc
  multirotor3d.cc
  bicycle.cc
  vehicle_registry.cc)
add_library(dnmpc::vehicle ALIAS dnmpc_vehicle)
target_include_directories(dnmpc_vehicle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_vehicle PUBLIC Eigen3::Eigen dnmpc::core PRIVATE dnmpc_warnings)
