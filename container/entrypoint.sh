#!/usr/bin/env bash
# dnmpc's container entrypoint (container/Containerfile), also what the multi-host test runs in
# each network namespace (tests/container/namespace_test.cc): writes this host's Fast DDS
# profile with dnmpc-profile, then runs one dnmpc program with it.
#
#   entrypoint.sh PROGRAM [ARGUMENTS...]     PROGRAM: agent, record, sim, mission or profile
#
# Environment (all optional; without DNMPC_ADDRESS the program runs with the profile it is
# given, by default loopback only):
#   DNMPC_ADDRESS          this host's IPv4 address: the only interface the program uses
#   DNMPC_PEERS            simple discovery: the other hosts' addresses, comma-separated
#   DNMPC_DISCOVERY        simple (default), server (this program is the discovery server) or
#                          client (of DNMPC_SERVER_ADDRESS)
#   DNMPC_SERVER_ADDRESS   client: the discovery server's address
#   DNMPC_SERVER_PORT      the discovery server's UDP port (default 11811)
#   DNMPC_PARTICIPANTS_PER_HOST  dnmpc programs per peer host (default 1: one per container)
#   DNMPC_PROFILE_OUT      where the profile is written (default /tmp/dnmpc-profile.xml)
#   DNMPC_BIN_DIR          where the dnmpc binaries are (default /opt/dnmpc/bin)
set -eu

bin="${DNMPC_BIN_DIR:-/opt/dnmpc/bin}"
if [ "$#" -lt 1 ]; then
  echo "entrypoint: expected a program (agent, record, sim, mission or profile) and its arguments" >&2
  exit 2
fi
program="$1"
shift
case "$program" in
  -h | --help)
    sed -n '2,/^set -eu/p' "$0" | sed '$d; s/^# \{0,1\}//'
    exit 0
    ;;
  agent | record | sim | mission | profile) ;;
  *)
    echo "entrypoint: unknown program '$program': expected agent, record, sim, mission or profile" >&2
    exit 2
    ;;
esac
if [ ! -x "$bin/dnmpc-$program" ]; then
  echo "entrypoint: no program $bin/dnmpc-$program (DNMPC_BIN_DIR=$bin)" >&2
  exit 2
fi

if [ -n "${DNMPC_ADDRESS:-}" ]; then
  profile="${DNMPC_PROFILE_OUT:-/tmp/dnmpc-profile.xml}"
  discovery="${DNMPC_DISCOVERY:-simple}"
  profile_args=(--address "$DNMPC_ADDRESS" --discovery "$discovery" --out "$profile"
    --participants-per-host "${DNMPC_PARTICIPANTS_PER_HOST:-1}")
  if [ "$discovery" = simple ] && [ -n "${DNMPC_PEERS:-}" ]; then
    profile_args+=(--peer "$DNMPC_PEERS")
  fi
  if [ "$discovery" != simple ]; then
    profile_args+=(--server-port "${DNMPC_SERVER_PORT:-11811}")
  fi
  if [ "$discovery" = client ]; then
    profile_args+=(--server-address "${DNMPC_SERVER_ADDRESS:?client discovery needs DNMPC_SERVER_ADDRESS}")
  fi
  if ! "$bin/dnmpc-profile" "${profile_args[@]}"; then
    echo "entrypoint: dnmpc-profile refused the environment's settings (above)" >&2
    exit 2
  fi
  export FASTRTPS_DEFAULT_PROFILES_FILE="$profile"
fi
exec "$bin/dnmpc-$program" "$@"
