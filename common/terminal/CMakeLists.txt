# Terminal ingredients: linearisation at cruise, DARE/LQR, closed-form level and the LMI
# (largest-volume) terminal set with its small log-det barrier solver.
add_library(dnmpc_terminal
  cruise_linearization.cc
  discrete_lqr.cc
  lmi_terminal_design.cc
  log_det_program.cc
  nonlinear_terminal_check.cc
  terminal_ingredients.cc
  terminal_set.cc
  agent_terminal.cc)
add_library(dnmpc::terminal ALIAS dnmpc_terminal)
target_include_directories(dnmpc_terminal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_terminal PUBLIC Eigen3::Eigen dnmpc::core dnmpc::settings PRIVATE dnmpc_warnings)
