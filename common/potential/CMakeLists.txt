# Collision potential Phi with spatially filtered weights (eq. colav_pot, Corollary 1).
add_library(dnmpc_potential
  collision_potential.cc
  filter_weights.cc
  spatial_filter_design.cc)
add_library(dnmpc::potential ALIAS dnmpc_potential)
target_include_directories(dnmpc_potential PUBLIC ${PROJECT_SOURCE_DIR})
# scenario_settings.h (CollisionSettings) is header-only on top of core.
target_link_libraries(dnmpc_potential PUBLIC Eigen3::Eigen dnmpc::core PRIVATE dnmpc_warnings)
