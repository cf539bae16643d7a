#!/usr/bin/env bash
# A fleet on loopback (issue 19): three warpvisd sharing one warp cache behind a real HAProxy
# running deploy/haproxy/haproxy.cfg as shipped (addresses from its environment variables).
#  1. Two daemons asked for the same uncached warp at once build it once (the cache's lock).
#  2. 24 sessions over 6 datasets through the proxy, at once: every dataset's sessions land on one
#     daemon (consistent hashing on ?dataset=), every session gets frames.
#  3. kill -9 the daemon of one dataset while the 24 sessions run: its sessions reconnect through
#     the proxy, restore their view and finish; every frame of every session equals the frame of
#     an undisturbed run (same pixels); sessions of the other daemons never reconnect.
#  4. SIGTERM (drain) another daemon while a client renders: the client is told, moves, finishes
#     with the same pixels; the daemon exits by itself with status 0.
# Times (reconnect after the kill, drain) are printed, not asserted.
set -euo pipefail
warpvisd=$1
warpvis=$2
client=$3
haproxy=${4:-haproxy}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../tool/daemon_address.sh"
if ! command -v "$haproxy" >/dev/null 2>&1; then
  echo "fleet: haproxy not installed (scripts/install-deps.sh installs it): skipped"
  exit 77
fi
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
ms() { echo $(( $(date +%s%N) / 1000000 )); }

source "$here/fleet_lib.sh"
fleet_datasets "$warpvis"
# Three daemons: one data root, one warp cache folder.
for n in 1 2 3; do fleet_daemon "$n" "$warpvisd" 0 --drain-seconds 20 --stop-timeout 10; done
ports=("$port1" "$port2" "$port3")
echo "daemons on ports ${ports[*]}"
names=()
while IFS=$'\t' read -r name _; do names+=("$name"); done < <("$client" list --url "ws://127.0.0.1:${ports[0]}")
[ "${#names[@]}" -eq 6 ] || { echo "expected 6 datasets, got: ${names[*]}"; exit 1; }
echo "datasets: ${names[*]}"

metric() {  # metric PORT NAME: the value of a counter on that daemon
  curl -fsS "http://127.0.0.1:$1/metrics" | awk -v n="$2" '$1 == n { print $2 }'
}

# 1. The same uncached warp asked of daemons 1 and 2 at once (straight, not through the proxy).
"$client" frames --url "ws://127.0.0.1:${ports[0]}" --dataset "${names[0]}" --steps 0:0 --size 96x72 \
  -o "$dir/w1/%05d.png" >"$dir/w1.log" 2>&1 &
a=$!
"$client" frames --url "ws://127.0.0.1:${ports[1]}" --dataset "${names[0]}" --steps 0:0 --size 96x72 \
  -o "$dir/w2/%05d.png" >"$dir/w2.log" 2>&1 &
b=$!
wait "$a" && wait "$b" || { cat "$dir/w1.log" "$dir/w2.log"; exit 1; }
built=$(( $(metric "${ports[0]}" warpvis_warp_cache_misses_total) + $(metric "${ports[1]}" warpvis_warp_cache_misses_total) ))
read_back=$(( $(metric "${ports[0]}" warpvis_warp_cache_hits_total) + $(metric "${ports[1]}" warpvis_warp_cache_hits_total) ))
waited=$(( $(metric "${ports[0]}" warpvis_warp_cache_waits_total) + $(metric "${ports[1]}" warpvis_warp_cache_waits_total) ))
echo "one warp asked of two daemons at once: built $built time(s), read $read_back time(s) ($waited after waiting for the other)"
[ "$built" -eq 1 ] && [ "$read_back" -eq 1 ]
cmp "$dir/w1/00000.png" "$dir/w2/00000.png"

# The proxy, as deploy/ ships it; its check interval short so a lost daemon is seen in ~0.4 s.
fleet_proxy "$haproxy"
echo "haproxy on $proxy (stats $stats), $(fleet_up) daemons up"
via="ws://127.0.0.1:$proxy"

# A session: 240 frames of 96x72 over the 24 steps through the proxy (long enough to be cut).
session() {  # session DATASET OUT
  "$client" frames --url "$via" --dataset "$1" --steps 0:23 --frames 240 --size 96x72 -o "$2/%05d.png"
}
frames_of() { ls "$1" 2>/dev/null | grep -c '\.png$' || true; }
# The reference frames of each dataset: an undisturbed session, alone.
for d in $(seq 0 5); do session "${names[$d]}" "$dir/ref$d" >"$dir/ref$d.log" 2>&1; done

# 2. 24 sessions over the 6 datasets, 4 each, all at once; once every one has frames, the
#    daemons' logs say where each dataset's sessions are.
client_pids=()
for k in $(seq 0 23); do
  session "${names[$((k % 6))]}" "$dir/s$k" >"$dir/s$k.log" 2>&1 &
  client_pids+=("$!")
done
for k in $(seq 0 23); do
  for _ in $(seq 1 1200); do [ "$(frames_of "$dir/s$k")" -ge 2 ] && break; sleep 0.025; done
  [ "$(frames_of "$dir/s$k")" -ge 2 ] || { cat "$dir/s$k.log"; echo "session $k got no frames"; exit 1; }
done
declare -A home
for d in $(seq 0 5); do
  held=()
  for n in 1 2 3; do
    c=$(grep -c "opens '${names[$d]}'" "$dir/d$n.log" || true)
    [ "$n" -le 2 ] && [ "$d" -eq 0 ] && c=$((c - 1))  # step 1's straight sessions
    [ "$c" -gt 0 ] && held+=("$n:$c")
  done
  echo "dataset ${names[$d]}: sessions per daemon ${held[*]} (its reference run and 4 sessions)"
  [ "${#held[@]}" -eq 1 ] || { echo "the sessions of ${names[$d]} are on several daemons"; exit 1; }
  [ "${held[0]#*:}" -eq 5 ]
  home[$d]=${held[0]%:*}
done

# 3. kill -9 the home of dataset 0 while the 24 sessions run: its sessions reconnect through the
#    proxy and finish with the reference's frames; the other daemons' sessions never notice.
victim=${home[0]}
eval "vpid=\$pid$victim"
declare -A at_kill
for k in $(seq 0 23); do at_kill[$k]=$(frames_of "$dir/s$k"); done
t0=$(ms)
kill -9 "$vpid"
for _ in $(seq 1 1200); do [ "$(frames_of "$dir/s0")" -gt "${at_kill[0]}" ] && break; sleep 0.005; done
echo "killed daemon $victim: session 0's next frame came $(( $(ms) - t0 )) ms later"
for k in $(seq 0 23); do wait "${client_pids[$k]}" || { cat "$dir/s$k.log"; exit 1; }; done
cut=0
for k in $(seq 0 23); do
  d=$((k % 6))
  for f in "$dir"/ref$d/*.png; do cmp "$f" "$dir/s$k/$(basename "$f")"; done
  if [ "${home[$d]}" = "$victim" ]; then
    # Far from its end at the kill, a session must have been cut; within 10 frames of it, the
    # rest may have been on the wire already (nothing to reconnect for), so either is right.
    if grep -q 'reconnected 1 time' "$dir/s$k.log"; then
      cut=$((cut + 1))
    elif [ "${at_kill[$k]}" -lt 230 ]; then
      cat "$dir/s$k.log"
      echo "session $k of the killed daemon did not reconnect"
      exit 1
    fi
  elif grep -q reconnected "$dir/s$k.log"; then
    cat "$dir/s$k.log"
    echo "session $k, of a daemon that stayed, was disturbed"
    exit 1
  fi
done
echo "$cut sessions cut by the kill reconnected; all 24 sessions' 240 frames equal the references"
[ "$cut" -ge 4 ]  # dataset 0's four sessions at least
other=""
for d in 1 2 3 4 5; do [ "${home[$d]}" != "$victim" ] && { other=$d; break; }; done
[ -n "$other" ] || { echo "every dataset hashed to one daemon"; exit 1; }

# 4. Drain the home of another dataset while a session of it runs.
drained=${home[$other]}
eval "dpid=\$pid$drained"
session "${names[$other]}" "$dir/drain" >"$dir/drain.log" 2>&1 &
moving=$!
for _ in $(seq 1 600); do [ "$(frames_of "$dir/drain")" -ge 4 ] && break; sleep 0.05; done
t0=$(ms)
kill -TERM "$dpid"
status=0
wait "$dpid" || status=$?
echo "daemon $drained drained and exited with status $status in $(( $(ms) - t0 )) ms"
[ "$status" -eq 0 ]
grep -q 'draining: 1 sessions told to reconnect' "$dir/d$drained.log"
wait "$moving" || { cat "$dir/drain.log"; exit 1; }
cat "$dir/drain.log"
grep -q 'reconnected 1 time' "$dir/drain.log"
for f in "$dir"/ref$other/*.png; do cmp "$f" "$dir/drain/$(basename "$f")"; done
echo "ok: the fleet keeps every session through a kill and a drain"
