# Mirrors agent/.
dnmpc_add_test(agent_test
  SOURCES delay_inbox_test.cc agent_core_test.cc agent_stepper_test.cc
  LIBS dnmpc::agent dnmpc::settings_yaml)
# The plant behind the controllers: the model by default, disturbances against physics.
dnmpc_add_test(vehicle_simulator_test SOURCES vehicle_simulator_test.cc
  LIBS dnmpc::agent dnmpc::settings_yaml)
# dnmpc-sim's vehicles: the closed loop's plant, the hold, bad commands dropped.
dnmpc_add_test(simulated_vehicles_test SOURCES simulated_vehicles_test.cc
  LIBS dnmpc::agent_daemon dnmpc::settings_yaml)
# The closed-loop outcome targets: tens of seconds of simulated flight, CPU heavy.
dnmpc_add_test(closed_loop_test SOURCES closed_loop_test.cc LIBS dnmpc::agent dnmpc::settings_yaml)
# Constraint-mode crossings in closed loop, scored by the collision benchmark's definition.
dnmpc_add_test(collision_constraints_test SOURCES collision_constraints_test.cc
  LIBS dnmpc::agent dnmpc::settings_yaml dnmpc::bench_collision)
# Rotated and mirrored copies of the paper scenario fly the transformed run (frame invariance).
dnmpc_add_test(frame_invariance_test SOURCES frame_invariance_test.cc
  LIBS dnmpc::agent dnmpc::settings_yaml dnmpc::scenario_generator dnmpc::bench_frame)
# Plan signatures over OpenSSL with a dnmpc-keys keystore, and AgentCore using them.
dnmpc_add_test(openssl_plan_signature_test SOURCES openssl_plan_signature_test.cc
  LIBS dnmpc::plan_crypto dnmpc::agent dnmpc::keys dnmpc::settings_yaml)
