# dnmpc-profile: the Fast DDS profile of one host of the fleet (also used by dnmpc-launch).
add_library(dnmpc_profile STATIC participant_profile.cc)
add_library(dnmpc::profile ALIAS dnmpc_profile)
target_include_directories(dnmpc_profile PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_profile PRIVATE dnmpc::dds dnmpc_warnings)

add_executable(dnmpc-profile main.cc)
target_link_libraries(dnmpc-profile PRIVATE dnmpc::cli dnmpc::profile CLI11::CLI11 dnmpc_warnings)
