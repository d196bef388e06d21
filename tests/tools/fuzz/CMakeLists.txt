# The fuzz targets on seeded mutations of genuine inputs (DNMPC_FUZZ_RUNS scales the count).
dnmpc_add_test(fuzz_targets_test
  SOURCES fuzz_targets_test.cc
  LIBS dnmpc::fuzz_targets)
