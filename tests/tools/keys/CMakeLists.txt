# The keystore (dnmpc-keys) and DDS Security with it on loopback.
dnmpc_add_test(keystore_test
  SOURCES keystore_test.cc
  LIBS dnmpc::keys dnmpc::dds dnmpc::settings_yaml)
target_compile_definitions(keystore_test PRIVATE DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")

# One identity per vehicle driver: a plain-Fast-DDS participant with driver 2's certificate may
# use vehicle 2's topics only (refused locally, and by agent 3 when it moves into vehicle 3's).
dnmpc_add_test(driver_identity_test
  SOURCES driver_identity_test.cc ../launch/plain_dds_loopback.cc
  LIBS dnmpc::keys dnmpc::dds dnmpc::settings_yaml dnmpc::idl fastrtps)
target_compile_definitions(driver_identity_test PRIVATE DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
target_include_directories(driver_identity_test PRIVATE ${PROJECT_SOURCE_DIR})
