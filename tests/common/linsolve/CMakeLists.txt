dnmpc_add_test(sparse_ldlt_test SOURCES sparse_ldlt_test.cc LIBS dnmpc::linsolve Eigen3::Eigen)
