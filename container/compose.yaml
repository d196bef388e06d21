# The paper's five agents and the recorder (with the lockstep clock), each in its own container
# on a private network that has no route out (internal: true), each with the profile that
# container/entrypoint.sh writes with dnmpc-profile: UDPv4 on the container's address alone,
# the other containers as unicast peers, and DDS Security from its own host directory of the
# fleet's keystore (required off loopback; docs/multi-host.md), mounted read-only at /keys:
#   build/bin/dnmpc-keys init keys/compose --scenario scenarios/paper_weak.yaml
#   for identity in recorder agent_1 agent_2 agent_3 agent_4 agent_5; do
#     build/bin/dnmpc-keys export keys/compose keys/compose-hosts/$identity --identity $identity
#   done
# The run directory lands in ./runs/compose.
#   podman-compose -f container/compose.yaml up      (or docker compose -f ... up)
# The same command lines and environment, in network namespaces instead of containers, are
# tests/container/namespace_test.cc.
x-dnmpc: &dnmpc
  image: dnmpc
  build:
    context: ..
    dockerfile: container/Containerfile
  networks: [fleet]
  environment: &environment
    DNMPC_PEERS: 10.77.0.10,10.77.0.11,10.77.0.12,10.77.0.13,10.77.0.14,10.77.0.15
    DNMPC_DISCOVERY: simple


services:
  recorder:
    <<: *dnmpc
    command: [record, --scenario, scenarios/paper_weak.yaml, --partition, compose,
              --out, /runs/compose, --clock, --keystore, /keys]
    volumes: ["../runs:/runs", "../keys/compose-hosts/recorder:/keys:ro"]
    environment: {<<: *environment, DNMPC_ADDRESS: 10.77.0.10}
    networks: {fleet: {ipv4_address: 10.77.0.10}}
  agent1:
    <<: *dnmpc
    command: [agent, --id, "1", --scenario, scenarios/paper_weak.yaml, --partition, compose,
              --keystore, /keys]
    volumes: ["../keys/compose-hosts/agent_1:/keys:ro"]
    environment: {<<: *environment, DNMPC_ADDRESS: 10.77.0.11}
    networks: {fleet: {ipv4_address: 10.77.0.11}}
  agent2:
    <<: *dnmpc
    command: [agent, --id, "2", --scenario, scenarios/paper_weak.yaml, --partition, compose,
              --keystore, /keys]
    volumes: ["../keys/compose-hosts/agent_2:/keys:ro"]
    environment: {<<: *environment, DNMPC_ADDRESS: 10.77.0.12}
    networks: {fleet: {ipv4_address: 10.77.0.12}}
  agent3:
    <<: *dnmpc
    command: [agent, --id, "3", --scenario, scenarios/paper_weak.yaml, --partition, compose,
              --keystore, /keys]
    volumes: ["../keys/compose-hosts/agent_3:/keys:ro"]
    environment: {<<: *environment, DNMPC_ADDRESS: 10.77.0.13}
    networks: {fleet: {ipv4_address: 10.77.0.13}}
  agent4:
    <<: *dnmpc
    command: [agent, --id, "4", --scenario, scenarios/paper_weak.yaml, --partition, compose,
              --keystore, /keys]
    volumes: ["../keys/compose-hosts/agent_4:/keys:ro"]
    environment: {<<: *environment, DNMPC_ADDRESS: 10.77.0.14}
    networks: {fleet: {ipv4_address: 10.77.0.14}}
  agent5:
    <<: *dnmpc
    command: [agent, --id, "5", --scenario, scenarios/paper_weak.yaml, --partition, compose,
              --keystore, /keys]
    volumes: ["../keys/compose-hosts/agent_5:/keys:ro"]
    environment: {<<: *environment, DNMPC_ADDRESS: 10.77.0.15}
    networks: {fleet: {ipv4_address: 10.77.0.15}}

networks:
  fleet:
    internal: true
    ipam:
      config:
        - subnet: 10.77.0.0/24
