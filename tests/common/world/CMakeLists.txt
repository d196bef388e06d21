dnmpc_add_test(obstacles_test SOURCES obstacles_test.cc LIBS dnmpc::world)
dnmpc_add_test(route_test SOURCES route_test.cc LIBS dnmpc::world)
