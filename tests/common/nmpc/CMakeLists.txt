dnmpc_add_test(nmpc_derivatives_test
  SOURCES local_problem_test.cc nlp_layout_test.cc
  LIBS dnmpc::nmpc)
dnmpc_add_test(local_controller_test SOURCES local_controller_test.cc LIBS dnmpc::nmpc dnmpc::ipopt)
dnmpc_add_test(retrying_solver_test SOURCES retrying_solver_test.cc LIBS dnmpc::nmpc)
add_subdirectory(terms)
