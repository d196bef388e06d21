dnmpc_add_test(ma27_compatible_test SOURCES ma27_compatible_test.cc
  LIBS dnmpc::ipopt dnmpc::linsolve dnmpc::nmpc Eigen3::Eigen)
