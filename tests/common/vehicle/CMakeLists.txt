dnmpc_add_test(vehicle_test
  SOURCES vehicle_models_test.cc vehicle_registry_test.cc model_specific_test.cc
  LIBS dnmpc::vehicle GTest::gmock)
