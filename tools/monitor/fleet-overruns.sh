#!/usr/bin/env bash
# Does watching a fleet slow it? A generated wedge formation (dnmpc-scenario formation --shape
# wedge --topology k-nearest --k 2 --seed 1, as tools/bench/fleet-scale.sh) flown in real time
# by dnmpc-launch through the discovery server (its default from 20 agents on), RUNS rounds of
# three runs: without the monitor, with dnmpc-monitor alone (plain lines on stdout, its web
# server with no client), and with the monitor and its page open in headless Chromium for the
# whole run (Chromium's own traffic off, names other than 127.0.0.1 unresolved, a dead proxy on
# 127.0.0.1:9 for anything else). Each run is alone in a private network namespace (unshare -n,
# loopback only: needs root), so nothing leaves the machine and no other DDS traffic meets it.
# Prints a Markdown table, one row per run: the overruns (agent steps longer than T,
# recorder_summary.yaml) and the skipped steps, overall and from t = 5 s (dnmpc-report's
# metrics.json real_time_after_5s); with the monitor, the records it took, those it dropped and
# its CPU; with the page, Chromium's CPU (all its processes).
# With MODE lockstep the fleet runs in lockstep instead and each row gives the wall time per
# simulated second, the agent processes' CPU per simulated second and agent (daemon.csv
# process_cpu_s, each agent's last record), and whether trajectories.csv is byte for byte the
# round's run without the monitor.
#   tools/monitor/fleet-overruns.sh [AGENTS] [DURATION_S] [RUNS] [MODE]   (50 22 2 realtime)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
agents="${1:-50}"
duration="${2:-22}"
runs="${3:-2}"
mode="${4:-realtime}"
[[ "$mode" =~ ^(realtime|lockstep)$ ]] || { echo "fleet-overruns: MODE: expected realtime or lockstep, found '$mode'" >&2; exit 2; }
bin="$here/build/bin"
for program in dnmpc-launch dnmpc-monitor dnmpc-scenario dnmpc-report; do
  [ -x "$bin/$program" ] || { echo "fleet-overruns: $bin/$program missing; build first (tools/build.sh)" >&2; exit 2; }
done
command -v chromium > /dev/null || { echo "fleet-overruns: chromium missing (tools/setup.sh installs it)" >&2; exit 2; }
work="$(mktemp -d /tmp/dnmpc_fleet_overruns.XXXXXX)"
trap 'rm -rf "$work"' EXIT
scenario="$work/wedge$agents.yaml"
"$bin/dnmpc-scenario" formation --shape wedge --agents "$agents" --topology k-nearest --k 2 \
  --seed 1 --base "$here/scenarios/paper_weak.yaml" --out "$scenario" > /dev/null

# One run in its own network namespace: $1 "without", "monitor" (plain lines, the web server
# with no client) or "page" (the monitor and its page in Chromium), $2 the run directory.
run_one() {
  unshare -n bash -c '
    set -euo pipefail
    ip link set lo up
    bin="$1" scenario="$2" out="$3" duration="$4" monitored="$5" mode="$6"
    "$bin/dnmpc-launch" "$scenario" --out "$out" --mode "$mode" --duration-s "$duration" \
      --discovery server --domain 7 --partition fleet --quiet --no-report > "$out.launch.log" 2>&1 &
    launcher=$!
    if [ "$monitored" != without ]; then
      # A program joining a fleet that discovers through the server is its client
      # (docs/multi-host.md): the monitor waits for the launcher to write the profile.
      profile="$out/profiles/discovery_client.xml"
      until [ -f "$profile" ] || ! kill -0 "$launcher" 2> /dev/null; do sleep 0.05; done
      FASTRTPS_DEFAULT_PROFILES_FILE="$profile" "$bin/dnmpc-monitor" --scenario "$scenario" \
        --domain 7 --partition fleet --plain \
        --http 127.0.0.1:0 > "$out.monitor.out" 2> "$out.monitor.err" &
      monitor=$!
      until grep -q "page at" "$out.monitor.err" 2> /dev/null || ! kill -0 "$monitor" 2> /dev/null; do sleep 0.05; done
      url="$(grep -o "http://127.0.0.1:[0-9]*/" "$out.monitor.err")"
    fi
    if [ "$monitored" = page ]; then
      # The page open for the whole run (4 frames a second for DURATION_S: ?frames=), its CPU
      # (all of Chromium'"'"'s processes: bash'"'"'s time of the waited-for child) kept.
      { TIMEFORMAT="%U %S"; time chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
        --disable-component-update --disable-sync --disable-extensions --no-pings \
        --proxy-server=127.0.0.1:9 "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1" \
        --user-data-dir="$out.chromium" --window-size=1400,800 --virtual-time-budget=600000 \
        --dump-dom "$url?frames=$(( ${duration%.*} * 4 ))" > "$out.page.html" 2> /dev/null ; } \
        2> "$out.chromium.time" &
      browser=$!
    fi
    status=0
    wait "$launcher" || status=$?
    [ "$monitored" = page ] && { wait "$browser" 2> /dev/null || true; }
    if [ "$monitored" != without ]; then
      # utime + stime of the monitor (clock ticks) before it is stopped.
      awk -v hz="$(getconf CLK_TCK)" "{ printf \"%.2f\", (\$14 + \$15) / hz }" "/proc/$monitor/stat" > "$out.monitor.cpu"
      kill -TERM "$monitor"
      wait "$monitor" || true
    fi
    exit $status
  ' bash "$bin" "$scenario" "$2" "$duration" "$1" "$mode"
}

summary_value() { awk -v key="$1" -F': ' '$1 == key { print $2 }' "$2/recorder_summary.yaml"; }
metric_value() {
  awk -v key="\"$1\"" -F': *' '/"real_time_after_5s"/ { inside = 1 }
    inside && $1 ~ key { gsub(/[ ,]/, "", $2); print $2; exit }' "$2/metrics.json"
}

# The agent processes' CPU per simulated second and agent: each agent's last process_cpu_s.
agent_cpu() {
  awk -F, -v d="$duration" -v n="$agents" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    $c["process_cpu_s"] != "" { last[$c["agent"]] = $c["process_cpu_s"] }
    END { for (a in last) sum += last[a]; printf "%.4f", sum / d / n }' "$1/daemon.csv"
}

echo "fleet-overruns: $agents agents, $duration s in $mode, $runs rounds without the monitor, with it, with it and its page" >&2
if [ "$mode" = realtime ]; then
  echo "| round | monitor | overruns (all steps) | skipped | overruns from 5 s | skipped from 5 s | monitor: records taken, dropped, CPU s; the page's Chromium: CPU s |"
  echo "|---|---|---|---|---|---|---|"
else
  echo "| round | monitor | wall s per sim s | agents' CPU s per sim s per agent | trajectories.csv | monitor: records taken, dropped, CPU s; the page's Chromium: CPU s |"
  echo "|---|---|---|---|---|---|"
fi
for run in $(seq 1 "$runs"); do
  for monitored in without monitor page; do
    out="$work/run_${run}_$monitored"
    echo "fleet-overruns: round $run, $monitored ..." >&2
    status=0
    run_one "$monitored" "$out" || status=$?
    if [ ! -f "$out/recorder_summary.yaml" ]; then
      echo "| $run | $monitored | run failed (dnmpc-launch exit $status) ||||||"
      continue
    fi
    taken="-"
    if [ "$monitored" != without ]; then
      taken="$(grep -o "[0-9]* records taken, dropped: [^;]*; [0-9]* steps missed" "$out.monitor.err" | tail -1), $(cat "$out.monitor.cpu") CPU s"
      if [ "$monitored" = page ]; then
        taken="$taken; Chromium $(awk '{ printf "%.2f", $1 + $2 }' "$out.chromium.time") CPU s"
      fi
    fi
    if [ "$mode" = lockstep ]; then
      same="the run without's bytes"
      cmp -s "$out/trajectories.csv" "$work/run_${run}_without/trajectories.csv" || same="DIFFERENT from the run without"
      printf '| %d | %s | %s | %s | %s | %s |\n' "$run" "$monitored" \
        "$(summary_value wall_s_per_sim_s "$out")" "$(agent_cpu "$out")" "$same" "$taken"
      continue
    fi
    "$bin/dnmpc-report" "$out" --no-plots > "$out.report.log" 2>&1 || true
    printf '| %d | %s | %s of %s (%s) | %s | %s of %s | %s | %s |\n' "$run" "$monitored" \
      "$(summary_value overrun_steps "$out")" "$(summary_value real_time_steps "$out")" \
      "$(summary_value overrun_rate "$out")" "$(summary_value skipped_steps "$out")" \
      "$(metric_value overruns "$out")" "$(metric_value agent_steps "$out")" \
      "$(metric_value skipped_steps "$out")" "$taken"
  done
done
