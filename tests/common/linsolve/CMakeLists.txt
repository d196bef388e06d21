dnmpc_add_test(sparse_ldlt_test SOURCES sparse_ldlt_test.cc LIBS dnmpc::linsolve Eigen3::Eigen)
dnmpc_add_test(matrix_market_test SOURCES matrix_market_test.cc LIBS dnmpc::linsolve)
dnmpc_add_test(captured_kkt_test SOURCES captured_kkt_test.cc LIBS dnmpc::linsolve Eigen3::Eigen)
