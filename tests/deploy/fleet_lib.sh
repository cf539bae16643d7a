# Sourced by tests/deploy/fleet.sh and bench/fleet.sh: a fleet of warpvisd behind HAProxy on
# loopback, running deploy/haproxy/haproxy.cfg as shipped (its addresses from the environment).
# The caller provides $dir (a scratch folder), $pids (an array its EXIT trap kills) and
# daemon_address (tests/tool/daemon_address.sh).

fleet_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

# A free loopback port: the kernel's pick (a start that finds it taken meanwhile tries again).
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

# fleet_datasets WARPVIS: six small datasets, each of its own shape, under $dir/data.
fleet_datasets() {
  local warpvis=$1 i=0 spec kind dims
  for spec in "shell 20x16x12" "box 18x14x12" "wall 20x14x10" "shell 14x18x10" "box 12x12x16" "wall 16x16x8"; do
    kind=${spec% *}
    dims=${spec#* }
    "$warpvis" make-grid "$kind" --dims "$dims" --steps 24 -o "$dir/data/ds$i" >/dev/null
    i=$((i + 1))
  done
}

# fleet_daemon N WARPVISD PORT [FLAGS...]: daemon N on PORT (0: any) over $dir/data with the
# shared warp cache $dir/warps; sets pidN and portN once it listens.
fleet_daemon() {
  local n=$1 warpvisd=$2 port=$3 pid url
  shift 3
  "$warpvisd" --data-root "$dir/data" --port "$port" --warp-cache "$dir/warps" --warp-voxels 32768 "$@" \
    >"$dir/d$n.log" 2>&1 &
  pid=$!
  pids+=("$pid")
  url=$(daemon_address "$pid" "$dir/d$n.log" 'http://127\.0\.0\.1:[0-9]*/' 600)
  port=${url#http://127.0.0.1:}
  eval "pid$n=$pid port$n=${port%/}"
}

# The daemons HAProxy's stats page says are UP.
fleet_up() {
  curl -fsS "http://127.0.0.1:$stats/;csv" | awk -F, '$1 == "warpvisd" && $2 ~ /^warpvisd[0-9]$/ && $18 == "UP"' | wc -l
}

# fleet_proxy HAPROXY: HAProxy in front of daemons 1..3 (port1..port3), a /readyz check every
# 200 ms (down after 2 failures, up after 1 success); sets proxy, stats and hp, and returns
# once all three daemons are UP.
fleet_proxy() {
  local haproxy=$1 attempt up=0 n=0
  for attempt in 1 2 3 4 5; do
    proxy=$(free_port)
    stats=$(free_port)
    WARPVIS_PROXY_BIND="127.0.0.1:$proxy" WARPVIS_STATS_BIND="127.0.0.1:$stats" \
      WARPVIS_DAEMON_1="127.0.0.1:$port1" WARPVIS_DAEMON_2="127.0.0.1:$port2" WARPVIS_DAEMON_3="127.0.0.1:$port3" \
      WARPVIS_CHECK_INTER=200ms WARPVIS_CHECK_FALL=2 WARPVIS_CHECK_RISE=1 \
      "$haproxy" -db -f "$fleet_root/deploy/haproxy/haproxy.cfg" >"$dir/haproxy.log" 2>&1 &
    hp=$!
    for _ in $(seq 1 100); do
      kill -0 "$hp" 2>/dev/null || break
      if curl -fsS "http://127.0.0.1:$proxy/readyz" >/dev/null 2>&1; then up=1; break; fi
      sleep 0.1
    done
    [ "$up" -eq 1 ] && break
    kill -9 "$hp" 2>/dev/null || true  # a port was taken meanwhile: another pair
  done
  [ "$up" -eq 1 ] || { cat "$dir/haproxy.log" >&2; echo "haproxy did not start" >&2; exit 1; }
  pids+=("$hp")
  for _ in $(seq 1 100); do
    n=$(fleet_up)
    [ "$n" -eq 3 ] && return 0
    sleep 0.1
  done
  echo "haproxy sees $n of 3 daemons up" >&2
  exit 1
}
