dnmpc_add_test(nmpc_terms_test SOURCES term_program_test.cc line_reference_test.cc
  LIBS dnmpc::nmpc_terms)
dnmpc_add_test(model_controller_test SOURCES model_controller_test.cc
  LIBS dnmpc::nmpc_terms dnmpc::ipopt)
dnmpc_add_test(term_allocation_test SOURCES term_allocation_test.cc LIBS dnmpc::nmpc_terms)
