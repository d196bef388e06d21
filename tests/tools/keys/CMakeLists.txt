# The keystore (dnmpc-keys) and DDS Security with it on loopback.
dnmpc_add_test(keystore_test
  SOURCES keystore_test.cc
  LIBS dnmpc::keys dnmpc::dds dnmpc::settings_yaml)
target_compile_definitions(keystore_test PRIVATE DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
