add_library(dnmpc_rundir run_writer.cc recorder_summary.cc)
add_library(dnmpc::rundir ALIAS dnmpc_rundir)
target_include_directories(dnmpc_rundir PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_rundir PUBLIC dnmpc::core PRIVATE dnmpc_warnings)
