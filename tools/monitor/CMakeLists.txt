# dnmpc-monitor: watch a running fleet in the terminal and in a web page, replay a run in the
# same page (docs/monitor.md). The page is compiled in (embed_page.cmake); the HTTP server is
# cpp-httplib, Debian's libcpp-httplib-dev (a shared library built with OpenSSL, zlib and
# Brotli support: its pkg-config flags must be used, they change the library's classes).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(monitor_page_cc ${CMAKE_CURRENT_BINARY_DIR}/generated/monitor_page.cc)
add_custom_command(
  OUTPUT ${monitor_page_cc}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/web/monitor.html
          -DOUTPUT=${monitor_page_cc} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/monitor.html ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the monitor's web page")

# The pure core: what the monitor knows of a fleet, its two views and the replay (no DDS).
add_library(dnmpc_monitor_core STATIC fleet_view.cc terminal_view.cc snapshot_json.cc
                                      run_replay.cc)
add_library(dnmpc::monitor_core ALIAS dnmpc_monitor_core)
target_include_directories(dnmpc_monitor_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_monitor_core
  PUBLIC dnmpc::settings dnmpc::bus
  PRIVATE dnmpc::analysis dnmpc::settings_yaml nlohmann_json::nlohmann_json dnmpc_warnings)

# The web server (cpp-httplib) and the live loop (Fast DDS).
add_library(dnmpc_monitor STATIC web_server.cc monitor.cc ${monitor_page_cc})
add_library(dnmpc::monitor ALIAS dnmpc_monitor)
target_include_directories(dnmpc_monitor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_monitor
  PUBLIC dnmpc::monitor_core
  PRIVATE dnmpc::dds PkgConfig::CPP_HTTPLIB Threads::Threads dnmpc_warnings)

add_executable(dnmpc-monitor main.cc)
target_link_libraries(dnmpc-monitor PRIVATE dnmpc::cli dnmpc::monitor dnmpc::settings_yaml
                                            CLI11::CLI11 dnmpc_warnings)
# Exported symbols name the frames of a crash's backtrace (common/core/crash_report.h).
set_target_properties(dnmpc-monitor PROPERTIES ENABLE_EXPORTS ON)
