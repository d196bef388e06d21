# Ipopt adapter: the only target that sees Ipopt. ma27_compatible.cc hands Ipopt our sparse
# LDL^T (common/linsolve) through MA27's calling convention.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(dnmpc_ipopt ipopt_solver.cc ipopt_clock.cc ma27_compatible.cc)
add_library(dnmpc::ipopt ALIAS dnmpc_ipopt)
target_include_directories(dnmpc_ipopt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_ipopt
  PUBLIC dnmpc::nmpc
  PRIVATE PkgConfig::IPOPT dnmpc::linsolve ${CMAKE_DL_LIBS} dnmpc_warnings)
