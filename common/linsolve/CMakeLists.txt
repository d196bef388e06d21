# Sparse LDL^T for the interior-point KKT systems (pure std; Ipopt sees it through
# common/ipopt/ma27_compatible.cc).
add_library(dnmpc_linsolve sparse_ldlt.cc)
add_library(dnmpc::linsolve ALIAS dnmpc_linsolve)
target_include_directories(dnmpc_linsolve PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_linsolve PRIVATE dnmpc_warnings)
