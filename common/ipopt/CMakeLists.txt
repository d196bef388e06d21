# Ipopt adapter: the only target that sees Ipopt.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(dnmpc_ipopt ipopt_solver.cc)
add_library(dnmpc::ipopt ALIAS dnmpc_ipopt)
target_include_directories(dnmpc_ipopt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_ipopt PUBLIC dnmpc::nmpc PRIVATE PkgConfig::IPOPT dnmpc_warnings)
