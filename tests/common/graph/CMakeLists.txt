# Tests of the graph module: topology and BTF blocks, formation geometry, waypoint references.
dnmpc_add_test(graph_test
  SOURCES topology_test.cc formation_test.cc waypoint_path_test.cc
  LIBS dnmpc::graph)
