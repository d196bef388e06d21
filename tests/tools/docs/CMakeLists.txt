# The generated pages of docs/ are current: each is regenerated and compared with the committed
# file; the failure says the command that regenerates it.

# docs/cli.md: the programs' --help as tools/gen-cli-doc.sh collects it (every program of bin).
add_test(NAME cli_doc
  COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=bash|${PROJECT_SOURCE_DIR}/tools/gen-cli-doc.sh|$<TARGET_FILE_DIR:dnmpc-agent>"
    -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/cli.md
    -DACTUAL=${CMAKE_CURRENT_BINARY_DIR}/cli.md
    "-DREGENERATE=tools/gen-cli-doc.sh build/bin > docs/cli.md"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_generated.cmake)

# docs/scenario-format.md: the scenario loader's keys (tools/docs/scenario_format.h).
add_test(NAME scenario_format_doc
  COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:dnmpc-scenario-format>"
    -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/scenario-format.md
    -DACTUAL=${CMAKE_CURRENT_BINARY_DIR}/scenario-format.md
    "-DREGENERATE=build/tools/docs/dnmpc-scenario-format > docs/scenario-format.md"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_generated.cmake)
