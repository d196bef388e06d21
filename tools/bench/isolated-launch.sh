# Sourced by the bench scripts (security-cost.sh, fleet-scale.sh), not run by itself:
#   isolated_launch LAUNCH SCENARIO OUT MODE DURATION_S [DNMPC-LAUNCH FLAGS...]
# runs `LAUNCH SCENARIO --out OUT --mode MODE --duration-s DURATION_S --quiet --no-report
# FLAGS...` alone in a private network namespace (unshare -n, loopback only: needs root), so
# that the loopback counters count this run's bytes and nothing else. Writes OUT.log (its
# output), OUT.time ("real user sys" seconds of the launcher and all its children) and
# OUT.bytes (loopback bytes sent during the run); returns the launcher's exit status.
isolated_launch() {
  unshare -n bash -c '
    set -euo pipefail
    ip link set lo up
    # /proc/net/dev is the namespace'"'"'s own (sysfs would show the host'"'"'s loopback).
    lo_tx() { awk -F"[: ]+" "/^ *lo:/ { print \$11 }" /proc/net/dev; }
    before=$(lo_tx)
    TIMEFORMAT="%R %U %S"
    status=0
    { time "$0" "$1" --out "$2" --mode "$3" --duration-s "$4" --quiet --no-report "${@:5}" \
        > "$2.log" 2>&1 ; } 2> "$2.time" || status=$?
    after=$(lo_tx)
    echo $((after - before)) > "$2.bytes"
    exit $status
  ' "$@"
}
