# Collision potential Phi with spatially filtered weights (eq. colav_pot, Corollary 1).
add_library(dnmpc_potential
  collision_potential.cc
  filter_weights.cc
  spatial_filter_design.cc)
add_library(dnmpc::potential ALIAS dnmpc_potential)
target_include_directories(dnmpc_potential PUBLIC ${PROJECT_SOURCE_DIR})
# dnmpc::settings for CollisionSettings (spatial_filter_design.h).
target_link_libraries(dnmpc_potential
  PUBLIC Eigen3::Eigen dnmpc::core dnmpc::settings
  PRIVATE dnmpc_warnings)
