# Tests mirror the source tree: tests/common/core/foo_test.cc tests common/core/foo.h.

# dnmpc_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable, its cases in ctest.
function(dnmpc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main dnmpc_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "DNMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(common)
add_subdirectory(tools)
add_subdirectory(agent)
add_subdirectory(container)
add_subdirectory(examples)

# Every relative link of README.md and docs/ resolves, anchors included.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME doc_links COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-doc-links.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The paper's numbers from one command (tools/reproduce.sh): paper_weak and paper_strong in one
# process each, every value of tools/reproduce/expected.tsv within its tolerance.
add_test(NAME reproduce_paper
         COMMAND ${PROJECT_SOURCE_DIR}/tools/reproduce.sh --out ${CMAKE_BINARY_DIR}/reproduce
                 --build-dir ${CMAKE_BINARY_DIR})
set_tests_properties(reproduce_paper PROPERTIES TIMEOUT 600)
