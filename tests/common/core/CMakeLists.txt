dnmpc_add_test(vehicle_model_test SOURCES vehicle_model_test.cc model_derivatives_test.cc angles_test.cc LIBS dnmpc::core)
dnmpc_add_test(crash_report_test SOURCES crash_report_test.cc LIBS dnmpc::core)
# Exported symbols name the backtrace's frames, as in dnmpc-agent and dnmpc-record.
set_target_properties(crash_report_test PROPERTIES ENABLE_EXPORTS ON)
