# Fast DDS adapter: topics, loopback-only participants, toIdl/fromIdl, the DDS trajectory bus.
# The generated IDL types live in idl/; they are pulled in here because the top level lists
# only common/ and tools/ (the guard lets idl/ move to the top level later).
if(NOT TARGET dnmpc_idl)
  add_subdirectory(${PROJECT_SOURCE_DIR}/idl ${PROJECT_BINARY_DIR}/idl)
endif()

add_library(dnmpc_dds
  conversions.cc
  participant.cc
  topic_qos.cc
  security.cc
  dds_trajectory_bus.cc
  sender_filter.cc)
add_library(dnmpc::dds ALIAS dnmpc_dds)
target_include_directories(dnmpc_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_dds
  PUBLIC dnmpc::core dnmpc::idl fastrtps fastcdr Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2 dnmpc_warnings)
