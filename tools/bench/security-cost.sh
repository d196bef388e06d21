#!/usr/bin/env bash
# What DDS Security costs on a multi-process run, side by side with the unsecured run:
#   tools/bench/security-cost.sh [SCENARIO] [DURATION_S] [MODE]
# (defaults: scenarios/paper_weak.yaml, 20 s, realtime). Each run is dnmpc-launch inside a
# private network namespace of its own (unshare -n, loopback only), so that the loopback byte
# counters count this run's bytes and nothing else. Needs root (for the namespace) and a build
# (tools/build.sh). Prints, per configuration: CPU seconds of all processes (agents, recorder,
# launcher) per simulated second, the agents' discovery time (each agent's "discovered N peers
# and matched X ms" line: mean and worst), the loopback bytes per simulated second and per plan
# packet sent (all traffic: discovery, plans, vehicle states, step logs, divided by the plans).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
scenario="${1:-$here/scenarios/paper_weak.yaml}"
duration="${2:-20}"
mode="${3:-realtime}"
launch="$here/build/bin/dnmpc-launch"
[ -x "$launch" ] || { echo "security-cost: $launch missing; build first (tools/build.sh)" >&2; exit 2; }
[ -f "$scenario" ] || { echo "security-cost: scenario '$scenario' not found" >&2; exit 2; }
work="$(mktemp -d /tmp/dnmpc_security_cost.XXXXXX)"
trap 'rm -rf "$work"' EXIT
# shellcheck source=tools/bench/isolated-launch.sh
source "$here/tools/bench/isolated-launch.sh"

run_one() {  # $1: label, $2...: extra dnmpc-launch flags
  local label="$1"; shift
  local out="$work/$label"
  isolated_launch "$launch" "$scenario" "$out" "$mode" "$duration" "$@"
  local cpu bytes plans discovery
  cpu=$(awk -v d="$duration" '{ printf "%.3f", ($2 + $3) / d }' "$out.time")
  bytes=$(cat "$out.bytes")
  plans=$(awk -F, 'NR > 1 && $2 == "sent"' "$out/packets.csv" | wc -l)
  discovery=$(grep -ho 'matched [0-9]* ms' "$out"/logs/agent_*.log |
              awk '{ s += $2; if ($2 > m) m = $2; n++ } END { printf "%.0f / %d", s / n, m }')
  printf '| %-10s | %21s | %26s | %26.0f | %24.0f |\n' "$label" "$cpu" "$discovery" \
    "$(awk -v b="$bytes" -v d="$duration" 'BEGIN { print b / d }')" \
    "$(awk -v b="$bytes" -v p="$plans" 'BEGIN { print b / p }')"
}

echo "security-cost: $(basename "$scenario"), $duration s, $mode, each run in its own network namespace"
echo "| run        | CPU s per simulated s | discovery ms, mean / worst | loopback bytes per sim s | loopback bytes per plan |"
echo "|---|---|---|---|---|"
run_one unsecured
run_one secured --secure
