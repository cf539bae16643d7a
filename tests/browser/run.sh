#!/usr/bin/env bash
# Real-browser tests of the web client: starts warpvisd (generated demo dataset, a temporary warp
# cache, a free port), drives Debian's chromium headless with playwright-core through
# client.test.mjs, saves screenshots and stops the daemon.
#
#   tests/browser/run.sh path/to/warpvisd [test file …]
#
# Screenshots go to $WARPVIS_ARTIFACTS (default: browser-artifacts/ next to warpvisd).
# CHROMIUM overrides the browser (default /usr/bin/chromium).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
warpvisd=$(realpath "${1:?usage: run.sh WARPVISD [test files]}")
shift
tests=()
for t in "$@"; do tests+=("$(realpath "$t")"); done
[ ${#tests[@]} -gt 0 ] || tests=("$here/client.test.mjs")

chromium=${CHROMIUM:-/usr/bin/chromium}
[ -x "$chromium" ] || { echo "run.sh: no browser at $chromium (apt-get install chromium, or scripts/install-deps.sh)"; exit 1; }
command -v node >/dev/null || { echo "run.sh: node is not installed"; exit 1; }

# One install for all the browser tests, which CTest may start at once on a fresh clone: under a
# lock, and judged by a mark written after npm has finished (a half-installed node_modules, which
# another run is still writing, would pass a test for the directory).
(
  flock 9
  if [ ! -f "$here/node_modules/.warpvis-installed" ]; then
    (cd "$here" && npm ci --no-audit --no-fund) >&2
    touch "$here/node_modules/.warpvis-installed"
  fi
) 9>"$here/.npm-install.lock"

artifacts=${WARPVIS_ARTIFACTS:-$(dirname "$warpvisd")/browser-artifacts}
mkdir -p "$artifacts"
dir=$(mktemp -d)
pidfile="$dir/warpvisd.pid"
log="$dir/warpvisd.log"

stop_daemon() {
  if [ -s "$pidfile" ]; then
    local pid
    pid=$(cat "$pidfile")
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
}
cleanup() {
  stop_daemon
  cp "$dir"/warpvisd*.log "$artifacts/" 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT

# The daemon's arguments without the port; the reconnect test restarts it with these and the same
# --port (its pid goes to $pidfile, so the cleanup above stops whichever daemon runs last).
# WARPVIS_BROWSER_DATASET serves that dataset file instead of the demo (run-zones.sh),
# WARPVIS_BROWSER_DATA_ROOT a catalog of a folder (run-real.sh).
if [ -n "${WARPVIS_BROWSER_DATA_ROOT:-}" ]; then  # a catalog of datasets (run-real.sh)
  daemon_args=(--data-root "$WARPVIS_BROWSER_DATA_ROOT" --warp-cache "$dir/warps" --log-level warn)
elif [ -n "${WARPVIS_BROWSER_DATASET:-}" ]; then
  daemon_args=(--dataset "$WARPVIS_BROWSER_DATASET" --warp-cache "$dir/warps" --log-level warn)
else
  daemon_args=(--demo "$dir/demo" --warp-cache "$dir/warps" --log-level warn)
fi
"$warpvisd" "${daemon_args[@]}" --port 0 >"$log" 2>&1 &
echo $! >"$pidfile"
disown  # the reconnect test kills it; no job notice for that
url=""
for _ in $(seq 1 300); do
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$log" || true)
  [ -n "$url" ] && break
  kill -0 "$(cat "$pidfile")" 2>/dev/null || { cat "$log"; echo "run.sh: warpvisd exited early"; exit 1; }
  sleep 0.1
done
[ -n "$url" ] || { cat "$log"; echo "run.sh: warpvisd printed no address"; exit 1; }
echo "run.sh: warpvisd at $url (artifacts: $artifacts)"

export WARPVIS_URL=$url WARPVISD="$warpvisd" WARPVISD_PIDFILE="$pidfile" WARPVISD_LOG_DIR="$dir"
export WARPVISD_ARGS_JSON
WARPVISD_ARGS_JSON=$(node -e 'console.log(JSON.stringify(process.argv.slice(1)))' -- "${daemon_args[@]}")
export WARPVIS_ARTIFACTS=$artifacts CHROMIUM=$chromium
cd "$here"
for t in "${tests[@]}"; do
  case "$t" in
    *.test.mjs) node --test --test-reporter=spec "$t" ;;
    *) node "$t" ;;  # e.g. measure.mjs
  esac
done
