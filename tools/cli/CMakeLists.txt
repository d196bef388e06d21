# dnmpc::cli: what every dnmpc program's main shares (command_line.h): --help and --version,
# the exit codes and their --help footer, errors on stderr prefixed with the program's name.
#
# The version is the project's (project(dnmpc VERSION ...)) and the git revision of the source
# tree when CMake configured it (git describe --always --dirty; "unknown" outside a checkout).
# A commit re-runs the configuration (CMAKE_CONFIGURE_DEPENDS on the git directory's logs/HEAD),
# so a build from a checkout names the commit it was built from.
set(DNMPC_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE revision RESULT_VARIABLE status
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(status EQUAL 0 AND NOT revision STREQUAL "")
    set(DNMPC_GIT_REVISION "${revision}")
  endif()
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_dir RESULT_VARIABLE status
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(status EQUAL 0 AND EXISTS "${git_dir}/logs/HEAD")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_dir}/logs/HEAD")
  endif()
endif()
configure_file(version_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version_config.h @ONLY)

add_library(dnmpc_cli STATIC version.cc command_line.cc)
add_library(dnmpc::cli ALIAS dnmpc_cli)
target_include_directories(dnmpc_cli PUBLIC ${PROJECT_SOURCE_DIR}
                                     PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(dnmpc_cli PUBLIC CLI11::CLI11 PRIVATE dnmpc_warnings)
