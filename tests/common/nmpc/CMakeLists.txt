dnmpc_add_test(nmpc_derivatives_test
  SOURCES model_derivatives_test.cc local_problem_test.cc
  LIBS dnmpc::nmpc)
