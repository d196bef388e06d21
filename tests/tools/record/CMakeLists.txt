# The recorder's ordering of step logs into a run directory, and the step-log messages'
# conversions (new topics of common/dds used by the daemons and the recorder).
dnmpc_add_test(recording_assembler_test
  SOURCES recording_assembler_test.cc
  LIBS dnmpc::record dnmpc::rundir)
dnmpc_add_test(step_log_conversion_test
  SOURCES step_log_conversion_test.cc
  LIBS dnmpc::dds dnmpc::codec)
target_compile_definitions(step_log_conversion_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
