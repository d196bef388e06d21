# Information graph (topology, BTF blocks, relays), formation geometry and waypoint references.
add_library(dnmpc_graph topology.cc formation.cc waypoint_path.cc)
add_library(dnmpc::graph ALIAS dnmpc_graph)
target_include_directories(dnmpc_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_graph
  PUBLIC dnmpc::core Eigen3::Eigen
  PRIVATE SuiteSparse::btf dnmpc_warnings)
