dnmpc_add_test(potential_test
  SOURCES
    collision_potential_test.cc
    filter_weights_test.cc
    potential_derivatives_test.cc
    spatial_filter_design_test.cc
  LIBS dnmpc::potential)
