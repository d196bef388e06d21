dnmpc_add_test(obstacles_test SOURCES obstacles_test.cc LIBS dnmpc::world)
