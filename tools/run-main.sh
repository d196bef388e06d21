#!/usr/bin/env bash
# README command 1: installs what is missing, builds, and runs the main scenario: the paper's
# section V set-up (scenarios/paper_weak.yaml) as one dnmpc-agent process per vehicle plus the
# recorder over Fast DDS on loopback, then the report. The arguments go to dnmpc-launch as they
# are (e.g. --in-process, --duration-s 30, --out DIR, a scenario file anywhere among them);
# without a scenario dnmpc-launch runs scenarios/paper_weak.yaml (its default, relative to the
# source tree, where this runs it). Without --out the run goes to
# runs/<scenario name>-<date>-<time>/ (dnmpc-launch makes it; two runs started in the same
# second get two directories), and the last line names it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
DNMPC_BUILD_PROGRESS=1 "$root/tools/build.sh"
cd "$root"
exec build/bin/dnmpc-launch "$@"   # runs dnmpc-report at the end
