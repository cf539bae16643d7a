#!/usr/bin/env bash
# The fleet's figures (issue 19), side by side in one run on this machine: three warpvisd behind
# HAProxy (deploy/haproxy/haproxy.cfg) against one warpvisd alone, over the six small datasets
# of tests/deploy/fleet_lib.sh. On a machine without a GPU every daemon renders on llvmpipe over
# the same CPU cores, so the fleet's throughput is bounded by those cores: what this shows is
# what the proxy costs and that it keeps the sessions, not GPU scaling.
#   throughput  SESSIONS sessions at once (SESSIONS/6 per dataset), FRAMES frames of 320x240
#               JPEG each: wall time from the first start to the last frame, frames/s
#   latency     one session, 48 frames of 64x48 one after another: ms per frame straight to
#               the dataset's daemon and through the proxy (the difference: the proxy's cost)
#   reconnect   kill -9 of a session's daemon mid-run: ms from the kill to its next frame
#               (through the proxy, another daemon, the view restored); the daemon restarted
#   drain       SIGTERM of a session's daemon mid-run: ms until the daemon exited and until the
#               session's next frame
#   rolling     every daemon drained and restarted in turn under one running session per
#               dataset: each session's longest gap between two frames
# Medians over RUNS runs.
#   bench/fleet.sh        knobs: BUILD [build/dev], HAPROXY [haproxy], RUNS [3], SESSIONS [24], FRAMES [24]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build/dev}"
HAPROXY="${HAPROXY:-haproxy}"
RUNS="${RUNS:-3}"
SESSIONS="${SESSIONS:-24}"
FRAMES="${FRAMES:-24}"
source "$ROOT/tests/tool/daemon_address.sh"
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
source "$ROOT/tests/deploy/fleet_lib.sh"
warpvisd="$BUILD/server/daemon/warpvisd"
client="$BUILD/client/cli/warpvis-client"
ms() { echo $(( $(date +%s%N) / 1000000 )); }
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

fleet_datasets "$BUILD/server/warpvis"
for n in 1 2 3; do fleet_daemon "$n" "$warpvisd" 0 --drain-seconds 20; done
fleet_proxy "$HAPROXY"
via="ws://127.0.0.1:$proxy"
alone="ws://127.0.0.1:$port1"
names=()
while IFS=$'\t' read -r name _; do names+=("$name"); done < <("$client" list --url "$alone")
# Warm: every dataset's warp in the shared cache, opened on its home daemon and on daemon 1.
for d in 0 1 2 3 4 5; do
  for url in "$via" "$alone"; do
    "$client" frames --url "$url" --dataset "${names[$d]}" --steps 0:0 --size 64x48 -o "$dir/warm/%05d.jpg" --force \
      >/dev/null 2>&1
  done
done

# throughput URL: wall ms of SESSIONS sessions at once.
throughput() {
  local url=$1 t0 k clients=()
  t0=$(ms)
  for k in $(seq 0 $((SESSIONS - 1))); do
    "$client" frames --url "$url" --dataset "${names[$((k % 6))]}" --steps "0:$((FRAMES - 1))" --size 320x240 \
      -o "$dir/t$k/%05d.jpg" --force >"$dir/t$k.log" 2>&1 &
    clients+=("$!")
  done
  for k in "${clients[@]}"; do wait "$k"; done
  echo $(( $(ms) - t0 ))
}
# job_ms LOG FRAMES: ms per frame from warpvis-client's "N frames written, …, S s".
job_ms() { awk -v n="$2" '/frames written/ { print 1000 * $(NF - 1) / n }' "$1"; }
latency() {
  "$client" frames --url "$1" --dataset "${names[0]}" --steps 0:23 --frames 48 --size 64x48 -o "$dir/l/%05d.jpg" \
    --force >"$dir/l.log" 2>&1
  job_ms "$dir/l.log" 48
}
home_of() {  # the daemon that opened dataset $1 last (the log lines' times), after a warm frame
  "$client" frames --url "$via" --dataset "$1" --steps 0:0 --size 64x48 -o "$dir/h/%05d.jpg" --force >/dev/null 2>&1
  local n best=1 last latest=""
  for n in 1 2 3; do
    last=$(grep "opens '$1'" "$dir/d$n.log" | tail -1 | cut -c2-13 || true)
    [[ -n "$last" && "$last" > "$latest" ]] && { latest=$last; best=$n; }
  done
  echo "$best"
}

one=(); three=(); direct=(); proxied=(); reconnect=(); drain_exit=(); drain_gap=()
for run in $(seq 1 "$RUNS"); do
  one+=("$(throughput "$alone")")
  three+=("$(throughput "$via")")
  # Straight to the dataset's home daemon (warm there), then the same through the proxy.
  home=$(home_of "${names[0]}")
  eval "hport=\$port$home"
  direct+=("$(latency "ws://127.0.0.1:$hport")")
  proxied+=("$(latency "$via")")
done
frames_all=$((SESSIONS * FRAMES))

# reconnect and drain: a session of dataset 0 through the proxy; its daemon goes mid-run.
gone() {  # gone SIGNAL: sets gone_exit and gone_gap (ms from the signal to the exit, to the next frame)
  local signal=$1 home hpid hport t0 before
  home=$(home_of "${names[0]}")
  eval "hpid=\$pid$home hport=\$port$home"
  rm -rf "$dir/g"
  "$client" frames --url "$via" --dataset "${names[0]}" --steps 0:23 --size 160x120 -o "$dir/g/%05d.jpg" \
    >"$dir/g.log" 2>&1 &
  local c=$!
  for _ in $(seq 1 600); do [ "$(ls "$dir/g" 2>/dev/null | wc -l)" -ge 4 ] && break; sleep 0.02; done
  before=$(ls "$dir/g" | wc -l)
  t0=$(ms)
  kill "-$signal" "$hpid"
  for _ in $(seq 1 2000); do [ "$(ls "$dir/g" | wc -l)" -gt "$before" ] && break; sleep 0.005; done
  gone_gap=$(( $(ms) - t0 ))
  wait "$hpid" 2>/dev/null || true
  gone_exit=$(( $(ms) - t0 ))
  wait "$c"
  # Back on its port, so the proxy has three daemons again.
  fleet_daemon "$home" "$warpvisd" "$hport" --drain-seconds 20
  for _ in $(seq 1 100); do [ "$(fleet_up)" -eq 3 ] && break; sleep 0.1; done
}
for run in $(seq 1 "$RUNS"); do
  gone KILL
  reconnect+=("$gone_gap")
  gone TERM
  drain_exit+=("$gone_exit")
  drain_gap+=("$gone_gap")
done

# rolling restart: one session per dataset runs through a drain and restart of every daemon in
# turn (SIGTERM, exit, start on the same port, UP again); each session's longest gap between two
# frames is what the restart cost it.
roll=()
for d in 0 1 2 3 4 5; do
  "$client" frames --url "$via" --dataset "${names[$d]}" --steps 0:23 --frames 100000 --size 64x48 \
    -o "$dir/r$d/%06d.jpg" >"$dir/r$d.log" 2>&1 &
  roll+=("$!")
done
for d in 0 1 2 3 4 5; do
  for _ in $(seq 1 600); do [ "$(ls "$dir/r$d" 2>/dev/null | wc -l)" -ge 4 ] && break; sleep 0.02; done
done
t0=$(ms)
for n in 1 2 3; do
  eval "rpid=\$pid$n rport=\$port$n"
  kill -TERM "$rpid"
  wait "$rpid" 2>/dev/null || true
  fleet_daemon "$n" "$warpvisd" "$rport" --drain-seconds 20
  for _ in $(seq 1 100); do [ "$(fleet_up)" -eq 3 ] && break; sleep 0.1; done
done
roll_ms=$(( $(ms) - t0 ))
sleep 0.5  # a few frames after the last restart
for p in "${roll[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
for p in "${roll[@]}"; do wait "$p" 2>/dev/null || true; done
gaps=()
for d in 0 1 2 3 4 5; do
  gaps+=("$(ls "$dir/r$d" | sort | while read -r f; do stat -c '%.3Y' "$dir/r$d/$f"; done |
    awk 'NR > 1 && $1 - prev > worst { worst = $1 - prev } { prev = $1 } END { printf "%d", 1000 * worst }')")
done
roll_frames=$(find "$dir"/r? -name '*.jpg' | wc -l)

m1=$(printf '%s\n' "${one[@]}" | median)
m3=$(printf '%s\n' "${three[@]}" | median)
md=$(printf '%s\n' "${direct[@]}" | median)
mp=$(printf '%s\n' "${proxied[@]}" | median)
echo "## Fleet on $(nproc) cores, $("$warpvisd" --version), $(haproxy -v | head -1 | cut -d' ' -f1-3); medians of $RUNS runs"
echo
echo "| measure | one daemon | three daemons behind HAProxy |"
echo "|---|---|---|"
echo "| $SESSIONS sessions x $FRAMES frames 320x240: wall ms | $m1 | $m3 |"
awk -v a="$m1" -v b="$m3" -v n="$frames_all" 'BEGIN { printf "| frames/s | %.1f | %.1f |\n", 1000 * n / a, 1000 * n / b }'
echo "| ms per 64x48 frame, one session (straight to its daemon / through the proxy) | $md | $mp |"
echo
echo "- proxy's added latency per frame: $(awk -v a="$md" -v b="$mp" 'BEGIN { printf "%.3f", b - a }') ms"
echo "- kill -9 of a session's daemon -> its next frame: $(printf '%s\n' "${reconnect[@]}" | median) ms (runs: ${reconnect[*]})"
echo "- rolling restart of all 3 daemons (drain, restart, UP) in $roll_ms ms under 6 running sessions: $roll_frames frames, each session's longest gap between frames: ${gaps[*]} ms"
echo "- SIGTERM drain -> daemon exited: $(printf '%s\n' "${drain_exit[@]}" | median) ms; -> the session's next frame: $(printf '%s\n' "${drain_gap[@]}" | median) ms"
