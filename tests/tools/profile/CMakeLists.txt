# dnmpc-profile's profiles, loaded by Fast DDS and used on loopback (simple and server).
dnmpc_add_test(participant_profile_test
  SOURCES participant_profile_test.cc
  LIBS dnmpc::profile dnmpc::dds)
target_compile_definitions(participant_profile_test PRIVATE
  DNMPC_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
