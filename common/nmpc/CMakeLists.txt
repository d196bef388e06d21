add_library(dnmpc_nmpc local_problem.cc local_controller.cc retrying_solver.cc nlp_layout.cc)
add_library(dnmpc::nmpc ALIAS dnmpc_nmpc)
target_include_directories(dnmpc_nmpc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_nmpc PUBLIC dnmpc::core dnmpc::potential PRIVATE dnmpc_warnings)
