# Sourced by the daemon scripts: waits until warpvisd (pid $1, log $2) prints an address
# matching the grep pattern $3, within $4 tenths of a second; prints it, or fails the script
# naming what went wrong (the daemon exited, or printed no address).
daemon_address() {
  local pid=$1 log=$2 pattern=$3 tries=$4 url=""
  for _ in $(seq 1 "$tries"); do
    url=$(grep -o "$pattern" "$log" || true)
    [ -n "$url" ] && { echo "$url"; return 0; }
    kill -0 "$pid" 2>/dev/null || { cat "$log" >&2; echo "warpvisd exited early" >&2; exit 1; }
    sleep 0.1
  done
  cat "$log" >&2
  echo "warpvisd printed no address matching $pattern" >&2
  exit 1
}
