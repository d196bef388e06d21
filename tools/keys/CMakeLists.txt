# dnmpc-keys: DDS Security keystores (openssl), used by dnmpc-launch --secure and the tests.
add_library(dnmpc_keys STATIC keystore.cc)
add_library(dnmpc::keys ALIAS dnmpc_keys)
target_include_directories(dnmpc_keys PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_keys PUBLIC dnmpc::settings dnmpc::dds PRIVATE dnmpc_warnings)

add_executable(dnmpc-keys main.cc)
target_link_libraries(dnmpc-keys PRIVATE dnmpc::cli dnmpc::keys dnmpc::settings_yaml CLI11::CLI11
                                         dnmpc_warnings)
