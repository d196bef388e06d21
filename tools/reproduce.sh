#!/usr/bin/env bash
# Reproduces the paper's section V numbers from one command: flies paper_weak and paper_strong
# in one process each (deterministic: the same numbers on every machine), writes their
# metrics.json with dnmpc-report, and prints the table of what the paper says, what dnmpc
# expects (tools/reproduce/expected.tsv) and what this run measured (also written to
# OUT/results.md). With --experiments it then runs every experiment whose tables
# docs/reproducing-the-paper.md quotes and that runs in one process (LQR against LMI, filters,
# codecs, delays, wire, disturbances: about 25 minutes on 2 cores) into OUT/experiments and
# lists their tables in OUT/experiments.md; --latency adds the latency experiment, which runs
# in real time (6 minutes) and depends on the machine. docs/reproducing-the-paper.md is that
# output at a stated commit.
# Usage: tools/reproduce.sh [--out DIR] [--build-dir DIR] [--experiments] [--latency]
# Exit codes: 0 every value within its tolerance, 1 a value outside it or a run failed,
# 2 bad usage.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="runs/reproduce"
bin="$root/build/bin"
experiments=0
latency=0
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?reproduce.sh: --out needs a directory}"; shift 2 ;;
    --build-dir) bin="${2:?reproduce.sh: --build-dir needs a directory}/bin"; shift 2 ;;
    --experiments) experiments=1; shift ;;
    --latency) experiments=1; latency=1; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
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
[ "$experiments" = 1 ] || exit "$status"

# The experiments: each writes its tables (markdown, CSV) and plot into its own directory.
run_logged() {  # NAME COMMAND...: runs COMMAND with its output in OUT/experiments/NAME.log
  local name="$1"; shift
  echo "reproduce: experiment $name (log: $out/experiments/$name.log)" >&2
  local started=$SECONDS
  "$@" >"$out/experiments/$name.log" 2>&1 ||
    { echo "reproduce.sh: experiment $name failed (log: $out/experiments/$name.log)" >&2; exit 1; }
  echo "reproduce: experiment $name done in $((SECONDS - started)) s" >&2
}
rm -rf "${out:?}/experiments"
mkdir -p "$out/experiments"
revision="$(git -C "$root" describe --always --dirty 2>/dev/null || echo 'an unknown commit')"
for design in paper_weak paper_weak_lmi; do
  run_logged "$design" "$bin/dnmpc-launch" "$root/scenarios/$design.yaml" --in-process --no-report \
    --out "$out/experiments/$design"
  run_logged "$design-report" "$bin/dnmpc-report" "$out/experiments/$design" --no-plots
done
run_logged lqr_vs_lmi "$bin/dnmpc-report" --compare "$out/experiments/paper_weak" \
  "$out/experiments/paper_weak_lmi" --out "$out/experiments/lqr_vs_lmi.md"
experiment_list=(filters codecs delays wire disturbances)
[ "$latency" = 1 ] && experiment_list+=(latency)
for experiment in "${experiment_list[@]}"; do
  run_logged "$experiment" "$bin/dnmpc-experiment" --out "$out/experiments" "$experiment"
done
{
  echo "# Experiments of docs/reproducing-the-paper.md"
  echo
  echo "Made by tools/reproduce.sh --experiments with the sources at $revision."
  echo
  echo "## LQR against LMI"
  echo
  cat "$out/experiments/lqr_vs_lmi.md"
  for experiment in "${experiment_list[@]}"; do
    for table in "$out/experiments/$experiment"/*.md; do
      [ -e "$table" ] || continue
      echo
      echo "## $experiment: $(basename "$table")"
      echo
      cat "$table"
    done
  done
} >"$out/experiments.md"
echo "reproduce: the experiments' tables in $out/experiments.md" >&2
exit "$status"
