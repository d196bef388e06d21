#!/usr/bin/env bash
# Reproduces the paper's section V numbers from one command: flies paper_weak and paper_strong
# in one process each (deterministic: the same numbers on every machine), writes their
# metrics.json with dnmpc-report, and prints the table of what the paper says, what dnmpc
# expects (tools/reproduce/expected.tsv) and what this run measured (also written to
# OUT/results.md). docs/reproducing-the-paper.md is that table at a stated commit; its figures
# and experiments have their own commands there.
# Usage: tools/reproduce.sh [--out DIR] [--build-dir DIR]
# Exit codes: 0 every value within its tolerance, 1 a value outside it or a run failed,
# 2 bad usage.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="runs/reproduce"
bin="$root/build/bin"
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?reproduce.sh: --out needs a directory}"; shift 2 ;;
    --build-dir) bin="${2:?reproduce.sh: --build-dir needs a directory}/bin"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ ! -x "$bin/dnmpc-launch" ]; then
  echo "reproduce.sh: no $bin/dnmpc-launch: build first (tools/build.sh)" >&2
  exit 2
fi
mkdir -p "$out"
for scenario in paper_weak paper_strong; do
  echo "reproduce: $scenario" >&2
  rm -rf "${out:?}/$scenario"
  "$bin/dnmpc-launch" "$root/scenarios/$scenario.yaml" --in-process --no-report --out "$out/$scenario" >"$out/$scenario.log" 2>&1 ||
    { echo "reproduce.sh: $scenario failed (log: $out/$scenario.log)" >&2; exit 1; }
  "$bin/dnmpc-report" "$out/$scenario" --no-plots >>"$out/$scenario.log" 2>&1 ||
    { echo "reproduce.sh: the report of $scenario failed (log: $out/$scenario.log)" >&2; exit 1; }
done
set +e
python3 "$root/tools/reproduce/check.py" "$root/tools/reproduce/expected.tsv" "$out" | tee "$out/results.md"
status=${PIPESTATUS[0]}
set -e
echo "reproduce: table in $out/results.md" >&2
exit "$status"
