# The agent's logic (shared by the in-process closed loop and the DDS daemon).
add_library(dnmpc_agent delay_model.cc delay_inbox.cc agent_core.cc closed_loop.cc)
add_library(dnmpc::agent ALIAS dnmpc_agent)
target_include_directories(dnmpc_agent PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dnmpc_agent
  PUBLIC dnmpc::nmpc dnmpc::ipopt dnmpc::codec dnmpc::graph dnmpc::bus dnmpc::settings
         dnmpc::terminal dnmpc::rundir
  PRIVATE dnmpc::settings_yaml dnmpc_warnings)
