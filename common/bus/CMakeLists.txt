add_library(dnmpc_bus in_memory_bus.cc)
add_library(dnmpc::bus ALIAS dnmpc_bus)
target_include_directories(dnmpc_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_bus PUBLIC dnmpc::core dnmpc::graph PRIVATE dnmpc_warnings)
