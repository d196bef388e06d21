#!/usr/bin/env bash
# Configures and builds dnmpc into build/ (binaries in build/bin). Used by the README's two
# commands; DNMPC_JOBS overrides the parallelism (default: the number of cores).
# DNMPC_BUILD_PROGRESS=1 prints the build's progress as one line per 5 % (with the elapsed time)
# instead of every compiler line, then what was built; errors are printed in full either way.
# A first build takes about 10 minutes on 2 cores (the generated DDS code and Eigen-heavy units).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${DNMPC_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
if [ "${DNMPC_BUILD_PROGRESS:-0}" != 1 ]; then
  exec cmake --build "$root/build" -j "$jobs" "$@"
fi
start=$(date +%s)
log="$root/build/last_build.log"
echo "build: building into build/ with $jobs jobs (a first build takes about 10 min on 2 cores; log: build/last_build.log)"
set +e
cmake --build "$root/build" -j "$jobs" "$@" 2>&1 | tee "$log" | awk -v start="$start" '
  match($0, /^\[ *[0-9]+%\]/) {
    percent = substr($0, RSTART + 1, RLENGTH - 3) + 0
    if (percent >= shown + 5) {
      shown = percent - percent % 5
      "date +%s" | getline now
      close("date +%s")
      printf "build: %3d %% after %d s\n", shown, now - start
      fflush()
    }
  }
  /error:|\*\*\*/ { print; fflush() }'
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "build: FAILED after $(( $(date +%s) - start )) s (exit $status); the full output is in build/last_build.log" >&2
  exit "$status"
fi
echo "build: done in $(( $(date +%s) - start )) s: $(ls "$root/build/bin" | tr '\n' ' ')"
