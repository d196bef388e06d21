#!/usr/bin/env bash
# The fleet at scale: generated wedge formations (a leader and followers, each hearing the two
# agents ahead of it nearest to its slot: dnmpc-scenario formation --shape wedge --topology
# k-nearest --k 2) of 5, 20 and 50 agents, each run as separate processes by dnmpc-launch, in
# lockstep and in real time, with simple discovery and with the discovery server:
#   tools/bench/fleet-scale.sh [DURATION_S] [AGENTS...]      (defaults: 20 s; 5 20 50)
# Each run is alone in a private network namespace (unshare -n, loopback only), so that the
# loopback counters count its bytes only. Needs root (for the namespace) and a build
# (tools/build.sh). Prints a Markdown table, one row per run:
#   CPU s per simulated s per agent: user + system CPU of every process of the run (agents,
#     recorder, launcher; start-up, discovery and shut-down included) / duration / agents; in
#     real time also the agent processes' own from t = 5 s (metrics.json real_time_after_5s
#     cpu_s_per_sim_s_per_agent, from daemon.csv process_cpu_s);
#   real time: overrun rate (agent steps longer than T, recorder_summary.yaml overrun_rate) and
#     the steps skipped by agents more than a step behind, overall and from t = 5 s (dnmpc-report
#     metrics.json real_time_after_5s); lockstep: wall s per simulated s;
#   discovery s: from the recorder's start until it had matched every agent (discovery_s);
#   DDS bytes per simulated s per agent: all loopback bytes of the run / duration / agents.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
duration="${1:-20}"
shift || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(5 20 50)
bin="$here/build/bin"
[ -x "$bin/dnmpc-launch" ] || { echo "fleet-scale: $bin/dnmpc-launch missing; build first (tools/build.sh)" >&2; exit 2; }
work="$(mktemp -d /tmp/dnmpc_fleet_scale.XXXXXX)"
trap 'rm -rf "$work"' EXIT
# shellcheck source=tools/bench/isolated-launch.sh
source "$here/tools/bench/isolated-launch.sh"

summary_value() { awk -v key="$1" -F': ' '$1 == key { print $2 }' "$2/recorder_summary.yaml"; }
# A key of the real_time_after_5s block of metrics.json (dnmpc-report writes it indented).
metric_value() {
  awk -v key="\"$1\"" -F': *' '/"real_time_after_5s"/ { inside = 1 }
    inside && $1 ~ key { gsub(/[ ,]/, "", $2); print $2; exit }' "$2/metrics.json"
}

run_one() {  # $1 agents, $2 mode, $3 discovery
  local agents="$1" mode="$2" discovery="$3"
  local scenario="$work/wedge$agents.yaml" out="$work/run_${agents}_${mode}_${discovery}"
  [ -f "$scenario" ] || "$bin/dnmpc-scenario" formation --shape wedge --agents "$agents" \
    --topology k-nearest --k 2 --seed 1 --base "$here/scenarios/paper_weak.yaml" \
    --out "$scenario" > /dev/null 2>&1
  echo "fleet-scale: $agents agents, $mode, $discovery discovery, $duration s ..." >&2
  local status=0  # a failed run is reported in its row
  isolated_launch "$bin/dnmpc-launch" "$scenario" "$out" "$mode" "$duration" \
    --discovery "$discovery" || status=$?
  if [ ! -f "$out/recorder_summary.yaml" ]; then
    printf '| %d | %s | %s | run failed: %s |||||\n' "$agents" "$mode" "$discovery" \
      "$(grep -m1 -E 'Assertion|killed|exit [1-9]' "$out.log" "$out"/logs/*.log 2>/dev/null | head -c 160)"
    return
  fi
  local cpu bytes timing discovery_s
  cpu=$(awk -v d="$duration" -v n="$agents" '{ printf "%.3f", ($2 + $3) / d / n }' "$out.time")
  bytes=$(awk -v b="$(cat "$out.bytes")" -v d="$duration" -v n="$agents" 'BEGIN { printf "%.0f", b / d / n }')
  discovery_s=$(summary_value discovery_s "$out")
  if [ "$mode" = realtime ]; then
    timing="$(summary_value overrun_rate "$out"): $(summary_value overrun_steps "$out") overruns in $(summary_value real_time_steps "$out") steps run, $(summary_value skipped_steps "$out") skipped"
    # From t = 5 s (dnmpc-report's metrics.json real_time_after_5s, docs/benchmarks.md's figure).
    if "$bin/dnmpc-report" "$out" --no-plots > "$out.report.log" 2>&1; then
      local steps5 overruns5 skipped5 rate5
      steps5=$(metric_value agent_steps "$out")
      overruns5=$(metric_value overruns "$out")
      skipped5=$(metric_value skipped_steps "$out")
      rate5=$(metric_value overrun_rate "$out")  # dnmpc-report's, not computed again here
      timing="$timing; from 5 s: $(awk -v r="$rate5" 'BEGIN { printf "%.2f %%", 100 * r }') ($overruns5 in $steps5, $skipped5 skipped)"
      local cpu_agents5 cpu5="n/a"
      cpu_agents5=$(metric_value cpu_agents "$out")
      if [ -n "$cpu_agents5" ] && [ "$cpu_agents5" -gt 0 ]; then
        cpu5="$(awk -v c="$(metric_value cpu_s_per_sim_s_per_agent "$out")" 'BEGIN { printf "%.4f", c }') ($cpu_agents5 agents)"
      fi
      cpu="$cpu; from 5 s, agent processes: $cpu5"
    fi
  else
    timing="$(summary_value wall_s_per_sim_s "$out") wall s per sim s"
  fi
  local failed=""
  if [ "$status" -ne 0 ]; then
    # Kept for the post-mortem: the work directory goes at exit.
    local kept
    kept="$(mktemp -d /tmp/dnmpc_fleet_failed.XXXXXX)"
    cp -r "$out" "$out.log" "$kept/" 2>/dev/null || true
    failed=" (dnmpc-launch exit $status: a process failed; run kept in $kept)"
    echo "fleet-scale: $agents agents, $mode, $discovery: dnmpc-launch exit $status, run kept in $kept" >&2
  fi
  printf '| %d | %s | %s | %s | %s | %s | %s |%s\n' "$agents" "$mode" "$discovery" "$cpu" \
    "$timing" "$discovery_s" "$bytes" "$failed"
}

echo "fleet-scale: wedge formations, $duration s each, each run in its own network namespace" >&2
echo "| agents | mode | discovery | CPU s per sim s per agent | overrun rate (real time) / wall s per sim s (lockstep) | discovery s | DDS bytes per sim s per agent |"
echo "|---|---|---|---|---|---|---|"
for agents in "${sizes[@]}"; do
  for mode in lockstep realtime; do
    for discovery in simple server; do
      run_one "$agents" "$mode" "$discovery"
    done
  done
done
