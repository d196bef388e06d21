dnmpc_add_test(ma27_compatible_test SOURCES ma27_compatible_test.cc
  LIBS dnmpc::ipopt dnmpc::linsolve dnmpc::nmpc Eigen3::Eigen)
dnmpc_add_test(ipopt_clock_test SOURCES ipopt_clock_test.cc
  LIBS dnmpc::ipopt dnmpc::nmpc Eigen3::Eigen)
dnmpc_add_test(ipopt_solver_test SOURCES ipopt_solver_test.cc
  LIBS dnmpc::ipopt dnmpc::nmpc Eigen3::Eigen)
