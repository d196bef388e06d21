# DDS topic types, generated at build time with fastddsgen into the build tree (never committed).
# -typeobject generates a TypeObject per type, registered before any participant exists
# (common/dds/participant.cc: a discovery thread building a remote endpoint's dynamic type
# raced with lazy registration). The plan readers' filter reads the CDR bytes and needs none.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(DNMPC_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/dnmpc.idl)
# Generated headers are included as "idl/dnmpc.h" through the target's include directory.
set(DNMPC_IDL_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(DNMPC_IDL_OUTPUT_DIR ${DNMPC_IDL_INCLUDE_DIR}/idl)
set(DNMPC_IDL_GENERATED_SOURCES
  ${DNMPC_IDL_OUTPUT_DIR}/dnmpc.cxx
  ${DNMPC_IDL_OUTPUT_DIR}/dnmpcPubSubTypes.cxx
  ${DNMPC_IDL_OUTPUT_DIR}/dnmpcTypeObject.cxx)
set(DNMPC_IDL_GENERATED_HEADERS
  ${DNMPC_IDL_OUTPUT_DIR}/dnmpc.h
  ${DNMPC_IDL_OUTPUT_DIR}/dnmpcPubSubTypes.h
  ${DNMPC_IDL_OUTPUT_DIR}/dnmpcTypeObject.h)

# fastddsgen's -d fails unless the directory exists, so create it in the same command.
add_custom_command(
  OUTPUT ${DNMPC_IDL_GENERATED_SOURCES} ${DNMPC_IDL_GENERATED_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DNMPC_IDL_OUTPUT_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -typeobject -d ${DNMPC_IDL_OUTPUT_DIR} ${DNMPC_IDL_FILE}
  DEPENDS ${DNMPC_IDL_FILE}
  COMMENT "Generating DDS types from idl/dnmpc.idl with fastddsgen"
  VERBATIM)

# Generated code stays in its own translation units and gets no project warnings.
add_library(dnmpc_idl ${DNMPC_IDL_GENERATED_SOURCES} ${DNMPC_IDL_GENERATED_HEADERS})
add_library(dnmpc::idl ALIAS dnmpc_idl)
target_include_directories(dnmpc_idl SYSTEM PUBLIC ${DNMPC_IDL_INCLUDE_DIR})
target_link_libraries(dnmpc_idl PUBLIC fastcdr fastrtps)
