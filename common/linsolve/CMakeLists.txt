# Sparse LDL^T for the interior-point KKT systems (pure std plus SuiteSparse's AMD for the
# approximate-minimum-degree order; Ipopt sees it through common/ipopt/ma27_compatible.cc).
find_path(AMD_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse)
find_library(AMD_LIBRARY amd)
if(NOT AMD_INCLUDE_DIR OR NOT AMD_LIBRARY)
  message(FATAL_ERROR "SuiteSparse AMD (amd.h, libamd) not found: install the Debian package "
                      "libsuitesparse-dev (bash tools/setup.sh installs it)")
endif()
add_library(dnmpc_linsolve sparse_ldlt.cc matrix_market.cc)
add_library(dnmpc::linsolve ALIAS dnmpc_linsolve)
target_include_directories(dnmpc_linsolve PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(dnmpc_linsolve SYSTEM PRIVATE ${AMD_INCLUDE_DIR})
target_link_libraries(dnmpc_linsolve PRIVATE ${AMD_LIBRARY} dnmpc_warnings)
