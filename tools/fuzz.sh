#!/usr/bin/env bash
# Longer fuzzing than the test suite's seeded runs: builds the fuzz targets of tools/fuzz with
# clang, libFuzzer and AddressSanitizer into build-fuzz/ and runs each for a time budget,
# the scenario target starting from the shipped scenarios, the packet target from scratch.
#   tools/fuzz.sh [SECONDS_PER_TARGET]        (default 60)
# Findings (crashing inputs) are written as build-fuzz/findings/<target>/crash-*; each run prints
# libFuzzer's executions per second and coverage. Needs clang (Debian: clang), not installed by
# tools/setup.sh since the test suite does not use it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
case "$seconds" in ''|*[!0-9]*) echo "tools/fuzz.sh: SECONDS_PER_TARGET must be a whole number, got '$seconds'" >&2; exit 2;; esac
command -v clang++ >/dev/null || { echo "tools/fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }
build="$root/build-fuzz"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DDNMPC_LIBFUZZER=ON -DDNMPC_BUILD_TESTS=OFF >/dev/null
echo "tools/fuzz.sh: building the fuzz targets with clang (first time: several minutes)"
cmake --build "$build" -j2 --target dnmpc-fuzz-packet dnmpc-fuzz-scenario
export DNMPC_SOURCE_DIR="$root"
for target in packet scenario; do
  corpus="$build/corpus/$target"
  findings="$build/findings/$target"
  mkdir -p "$corpus" "$findings"
  if [ "$target" = scenario ]; then cp "$root"/scenarios/*.yaml "$corpus"/; fi
  echo "tools/fuzz.sh: fuzzing $target for $seconds s"
  "$build/tools/fuzz/dnmpc-fuzz-$target" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" 2>&1 | grep -E "stat::|Done|ERROR|SUMMARY|crash-" || true
  echo "tools/fuzz.sh: $target findings: $(find "$findings" -type f | wc -l)"
done
