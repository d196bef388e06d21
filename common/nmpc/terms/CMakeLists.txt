# The model-generic NMPC program as a list of terms over one stage layout.
add_library(dnmpc_nmpc_terms
  term_program.cc
  dynamics_term.cc
  tracking_terms.cc
  bounds_terms.cc
  separation_term.cc
  potential_term.cc
  model_controller.cc
  line_reference.cc
  crowd_flight.cc)
add_library(dnmpc::nmpc_terms ALIAS dnmpc_nmpc_terms)
target_include_directories(dnmpc_nmpc_terms PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_nmpc_terms PUBLIC dnmpc::vehicle dnmpc::world dnmpc::nmpc PRIVATE dnmpc_warnings)
