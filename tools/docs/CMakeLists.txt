# Generators of the pages of docs/ that are derived from the code, each checked by a ctest that
# regenerates it and compares (tests/tools/docs): docs/scenario-format.md from the scenario
# loader's field tables (scenario_format.h). A developer's tool, built beside the tree
# (build/tools/docs/), not among the programs of build/bin.
add_library(dnmpc_docs STATIC scenario_format.cc)
add_library(dnmpc::docs ALIAS dnmpc_docs)
target_include_directories(dnmpc_docs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_docs PUBLIC dnmpc::settings_yaml PRIVATE dnmpc_warnings)

add_executable(dnmpc-scenario-format scenario_format_main.cc)
target_link_libraries(dnmpc-scenario-format PRIVATE dnmpc::docs dnmpc::cli dnmpc_warnings)
set_target_properties(dnmpc-scenario-format PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools/docs)
