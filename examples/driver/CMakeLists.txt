# dnmpc-driver-example: the template of a vehicle driver (docs/vehicle-interface.md). Its DDS
# side (fleet_link) uses only the plain Fast DDS API and the IDL's generated types; the robot's
# I/O is vehicle_io.h (a stand-in plant here); the command line follows the project's
# convention (tools/cli).
add_library(dnmpc_driver_example STATIC fleet_link.cc vehicle_io.cc)
add_library(dnmpc::driver_example ALIAS dnmpc_driver_example)
target_include_directories(dnmpc_driver_example PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_driver_example PUBLIC dnmpc::idl fastrtps PRIVATE dnmpc_warnings)

add_executable(dnmpc-driver-example driver_main.cc)
target_link_libraries(dnmpc-driver-example PRIVATE dnmpc::driver_example dnmpc::cli CLI11::CLI11
                                                   dnmpc_warnings)
