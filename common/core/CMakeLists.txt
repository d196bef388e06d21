add_library(dnmpc_core vehicle_model.cc model_derivatives.cc)
add_library(dnmpc::core ALIAS dnmpc_core)
target_include_directories(dnmpc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_core PUBLIC Eigen3::Eigen PRIVATE dnmpc_warnings)
