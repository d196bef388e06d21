# The static world: obstacles and the operating area (pure geometry over Eigen).
add_library(dnmpc_world obstacles.cc route.cc)
add_library(dnmpc::world ALIAS dnmpc_world)
target_include_directories(dnmpc_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_world PUBLIC Eigen3::Eigen PRIVATE dnmpc_warnings)
