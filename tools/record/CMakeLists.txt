# dnmpc-record: the recorder (and lockstep clock) of multi-process runs.
add_library(dnmpc_record STATIC recording_assembler.cc recorder.cc)
add_library(dnmpc::record ALIAS dnmpc_record)
target_include_directories(dnmpc_record PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_record
  PUBLIC dnmpc::rundir dnmpc::dds dnmpc::settings
  PRIVATE dnmpc::agent_daemon dnmpc::settings_yaml dnmpc_warnings)

add_executable(dnmpc-record main.cc)
target_link_libraries(dnmpc-record PRIVATE dnmpc::cli dnmpc::record dnmpc::settings_yaml CLI11::CLI11
                                           dnmpc_warnings)
# Exported symbols name the frames of a crash's backtrace (common/core/crash_report.h).
set_target_properties(dnmpc-record PROPERTIES ENABLE_EXPORTS ON)
