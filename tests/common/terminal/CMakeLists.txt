dnmpc_add_test(terminal_test
  SOURCES
    cruise_linearization_test.cc
    discrete_lqr_test.cc
    log_det_program_test.cc
    terminal_ingredients_test.cc
  LIBS dnmpc::terminal)
