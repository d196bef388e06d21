# Fuzz targets (packets as an agent receives them, scenario files). The test suite runs them on
# seeded mutations (tests/tools/fuzz); tools/fuzz.sh builds them for libFuzzer with clang
# (-DDNMPC_LIBFUZZER=ON) and runs them for longer.
add_library(dnmpc_fuzz_targets STATIC fuzz_targets.cc)
add_library(dnmpc::fuzz_targets ALIAS dnmpc_fuzz_targets)
target_include_directories(dnmpc_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_fuzz_targets
  PRIVATE dnmpc::agent dnmpc::settings_yaml dnmpc_warnings)

if(DNMPC_LIBFUZZER)
  foreach(target packet scenario)
    add_executable(dnmpc-fuzz-${target} libfuzzer_main.cc)
    target_compile_definitions(dnmpc-fuzz-${target} PRIVATE DNMPC_FUZZ_TARGET=fuzz_${target}
      DNMPC_FUZZ_TARGET_NAME="fuzz_${target}")
    target_link_libraries(dnmpc-fuzz-${target} PRIVATE dnmpc::fuzz_targets)
    target_link_options(dnmpc-fuzz-${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
