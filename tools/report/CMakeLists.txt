# dnmpc-report: metrics, figures (plot_run.py under /usr/bin/python3) and report.md of a run.
add_library(dnmpc_report STATIC report.cc compare.cc)
add_library(dnmpc::report ALIAS dnmpc_report)
target_include_directories(dnmpc_report PUBLIC ${PROJECT_SOURCE_DIR})
# The plotting script is found in the source tree this was configured from.
target_compile_definitions(dnmpc_report PRIVATE DNMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dnmpc_report
  PUBLIC dnmpc::analysis dnmpc::settings nlohmann_json::nlohmann_json
  PRIVATE dnmpc::settings_yaml dnmpc::child_process yaml-cpp dnmpc_warnings)

add_executable(dnmpc-report main.cc)
target_link_libraries(dnmpc-report PRIVATE dnmpc::cli dnmpc::report CLI11::CLI11 dnmpc_warnings)
