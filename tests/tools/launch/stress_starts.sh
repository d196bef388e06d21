#!/usr/bin/env bash
# Starts the five-agent formation (paper_weak, lockstep, 1 simulated s) RUNS times (default
# 200), each time with an outsider (build/tests/dds_intruder, plain Fast DDS) joining at a
# random moment of the start-up and leaving at a random moment, core dumps kept:
#   tests/tools/launch/stress_starts.sh [RUNS] [OUT_DIR]
# Prints one line per failed start and a summary (starts, clean exits, failures, core dumps).
# Everything stays on loopback (the programs' default QoS and the intruder's). Progress every
# 10 starts. Exit 0 only when every start ended cleanly without a core dump.
set -uo pipefail
here="$(cd "$(dirname "$0")/../../.." && pwd)"
runs="${1:-200}"
out="${2:-$(mktemp -d /tmp/dnmpc_stress_starts.XXXXXX)}"
launch="$here/build/bin/dnmpc-launch"
intruder="$here/build/tests/dds_intruder"
for program in "$launch" "$intruder"; do
  [ -x "$program" ] || { echo "stress_starts: $program missing; build first" >&2; exit 2; }
done
mkdir -p "$out"
ulimit -c unlimited
clean=0; failed=0; cores=0
start_time=$SECONDS
for i in $(seq 1 "$runs"); do
  dir="$out/run_$i"
  mkdir -p "$dir"
  domain=$(( (RANDOM % 200) + 1 ))
  partition="dnmpc_stress_$$_$i"
  join_ms=$(( RANDOM % 1500 ))
  stay_s="0.$(( (RANDOM % 9) + 1 ))"
  # Core files land in the working directory (kernel.core_pattern "core" here).
  ( cd "$dir" && exec "$launch" "$here/scenarios/paper_weak.yaml" --out "$dir/run" \
      --duration-s 1 --quiet --no-report --domain "$domain" --partition "$partition" \
      > "$dir/launch.log" 2>&1 ) &
  launcher=$!
  ( cd "$dir" && exec "$intruder" --domain "$domain" --partition "$partition" \
      --join-after-ms "$join_ms" --seconds "$stay_s" > "$dir/intruder.log" 2>&1 ) &
  outsider=$!
  wait "$launcher"; code=$?
  wait "$outsider"; intruder_code=$?
  found=$(find "$dir" -name 'core*' -type f | wc -l)
  cores=$((cores + found))
  if [ "$code" -eq 0 ] && [ "$intruder_code" -eq 0 ] && [ "$found" -eq 0 ]; then
    clean=$((clean + 1))
    rm -rf "$dir"
  else
    failed=$((failed + 1))
    echo "start $i: dnmpc-launch exit $code, intruder exit $intruder_code, $found core dump(s), joined after $join_ms ms; kept in $dir"
    grep -h "killed by signal\|fatal signal" "$dir/launch.log" | head -5
  fi
  if (( i % 10 == 0 )); then
    echo "stress_starts: $i / $runs starts, $clean clean, $failed failed, $((SECONDS - start_time)) s" >&2
  fi
done
echo "stress_starts: $runs starts with an outsider joining at random: $clean clean, $failed failed, $cores core dumps ($((SECONDS - start_time)) s; failures kept in $out)"
[ "$failed" -eq 0 ]
