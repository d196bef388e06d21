dnmpc_add_test(vehicle_model_test SOURCES vehicle_model_test.cc angles_test.cc LIBS dnmpc::core)
