#!/usr/bin/env bash
# Longer fuzzing than the test suite's seeded runs: builds the fuzz targets of tools/fuzz with
# clang, libFuzzer and AddressSanitizer into build-fuzz/ and runs each for a time budget,
# coverage-guided: the scenario target starting from the shipped scenarios, the packet target
# from a genuine packet (the target writes it, DNMPC_FUZZ_SEED_DIR). The corpora in
# build-fuzz/corpus/ grow from run to run.
#   tools/fuzz.sh [SECONDS_PER_TARGET]        (default 60)
# Findings (crashing inputs) are written as build-fuzz/findings/<target>/crash-*; each run prints
# libFuzzer's executions, coverage and corpus size; the full output is build-fuzz/<target>.log.
# Needs clang (Debian: clang), not installed by tools/setup.sh since the test suite does not use
# it. Exits 1 when a target found something.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
case "$seconds" in ''|*[!0-9]*) echo "tools/fuzz.sh: SECONDS_PER_TARGET must be a whole number, got '$seconds'" >&2; exit 2;; esac
command -v clang++ >/dev/null || { echo "tools/fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }
build="$root/build-fuzz"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DDNMPC_LIBFUZZER=ON -DDNMPC_BUILD_TESTS=OFF >/dev/null
echo "tools/fuzz.sh: building the fuzz targets with clang (first time: several minutes)"
cmake --build "$build" -j2 --target dnmpc-fuzz-packet dnmpc-fuzz-scenario
export DNMPC_SOURCE_DIR="$root"
found=0
for target in packet scenario; do
  corpus="$build/corpus/$target"
  findings="$build/findings/$target"
  log="$build/$target.log"
  mkdir -p "$corpus" "$findings"
  if [ "$target" = scenario ]; then cp "$root"/scenarios/*.yaml "$corpus"/; fi
  echo "tools/fuzz.sh: fuzzing $target for $seconds s"
  status=0  # libFuzzer exits non-zero on a finding
  DNMPC_FUZZ_SEED_DIR="$corpus" "$build/bin/dnmpc-fuzz-$target" -max_total_time="$seconds" \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1 || status=$?
  grep -E "INITED|DONE|^Done|^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)|ERROR|SUMMARY|crash-" "$log" || true
  count="$(find "$findings" -type f | wc -l)"
  echo "tools/fuzz.sh: $target: libFuzzer exit status $status, corpus $(find "$corpus" -type f | wc -l) inputs, findings $count (full output: $log)"
  if [ "$status" -ne 0 ] || [ "$count" -ne 0 ]; then found=1; fi
done
exit "$found"
