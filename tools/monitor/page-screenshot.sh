#!/usr/bin/env bash
# A screenshot of dnmpc-monitor's page replaying a run (docs/monitor.md's figure):
#   tools/monitor/page-screenshot.sh RUN_DIR STEP OUT.png [WIDTH,HEIGHT [VIEW]]
# (default 1400,800; VIEW whole, the run's extent, or follow, zoomed on the fleet)
# Serves RUN_DIR with dnmpc-monitor --replay on a free port of 127.0.0.1, opens it in headless
# Chromium at ?step=STEP (Chromium's own network traffic off, every name but 127.0.0.1 resolved
# to nothing, anything else sent to a proxy on 127.0.0.1:9 where nothing listens) and stops the
# monitor by its PID.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
[ $# -ge 3 ] || { echo "usage: $0 RUN_DIR STEP OUT.png [WIDTH,HEIGHT]" >&2; exit 2; }
run="$1" step="$2" out="$3" size="${4:-1400,800}" view="${5:-whole}"
[[ "$view" =~ ^(whole|follow)$ ]] || { echo "page-screenshot: VIEW: expected whole or follow, found '$view'" >&2; exit 2; }
[[ "$step" =~ ^[0-9]+$ ]] || { echo "page-screenshot: STEP: expected a step number, found '$step'" >&2; exit 2; }
[[ "$size" =~ ^[0-9]+,[0-9]+$ ]] || { echo "page-screenshot: size: expected WIDTH,HEIGHT, found '$size'" >&2; exit 2; }
work="$(mktemp -d /tmp/dnmpc_page_screenshot.XXXXXX)"
"$here/build/bin/dnmpc-monitor" --replay "$run" --http 127.0.0.1:0 2> "$work/monitor.err" &
monitor=$!
trap 'kill "$monitor" 2> /dev/null || true; wait "$monitor" 2> /dev/null || true; rm -rf "$work"' EXIT
until grep -q "http://" "$work/monitor.err"; do
  kill -0 "$monitor" 2> /dev/null || { cat "$work/monitor.err" >&2; exit 2; }
  sleep 0.05
done
url="$(grep -o "http://127.0.0.1:[0-9]*/" "$work/monitor.err")?step=$step&view=$view"
chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
  --disable-component-update --disable-sync --disable-extensions --no-pings \
  --proxy-server=127.0.0.1:9 "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1" \
  --user-data-dir="$work/profile" --window-size="$size" --virtual-time-budget=15000 \
  --screenshot="$(realpath -m "$out")" "$url" 2> "$work/chromium.err" > /dev/null
echo "page-screenshot: $out (step $step of $run)"
