#!/usr/bin/env bash
# Configures and builds dnmpc into build/ (binaries in build/bin). Used by the README's two
# commands; DNMPC_JOBS overrides the parallelism (default: the number of cores).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${DNMPC_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j "$jobs" "$@"
