#!/usr/bin/env bash
# Checks deploy/systemd/warpvisd@.service (the per-GPU template) and its example instance
# config deploy/systemd/0.toml, offline:
#  1. `systemd-analyze verify` on the instance warpvisd@0.service. It needs no running systemd,
#     but it only *warns* about unknown keys and bad values (exit status 0), so any output that
#     names the unit counts as a failure. It also insists that ExecStart's binary exists: the
#     check runs on a copy whose /usr/local/bin/warpvisd points at a stub (nothing is installed).
#  2. Static checks of what the fleet relies on and systemd cannot know: SIGTERM drain with
#     TimeoutStopSec longer than --drain-seconds + --stop-timeout, the GPU index passed as --egl-device, device
#     nodes left visible, the shared cache, the config handed over.
#  3. 0.toml parses as TOML and uses only names warpvisd knows (from `warpvisd --help` when the
#     binary is given), and none of the ones the unit sets itself.
# Step 1 is skipped (with a message) where systemd-analyze is missing; steps 2-3 always run.
#   tests/deploy/check_systemd.sh [WARPVISD]
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
dir="$here/../../deploy/systemd"
unit="$dir/warpvisd@.service"
toml="$dir/0.toml"
warpvisd="${1:-}"
failures=0
fail() { echo "check_systemd: FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "check_systemd: ok: $*"; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# --- 1. systemd-analyze verify --------------------------------------------------------------
if command -v systemd-analyze >/dev/null 2>&1; then
  printf '#!/bin/sh\nexit 0\n' >"$tmp/warpvisd"
  chmod +x "$tmp/warpvisd"
  sed "s#/usr/local/bin/warpvisd#$tmp/warpvisd#g" "$unit" >"$tmp/warpvisd@.service"
  # --man=no: the Documentation= link is a file the install step creates, not a man page.
  if ! out="$(cd "$tmp" && systemd-analyze verify --man=no ./warpvisd@0.service 2>&1)"; then
    fail "systemd-analyze verify exited non-zero:"
    echo "$out"
  else
    # Keep only lines about our unit (other units on the host may have their own complaints).
    ours="$(printf '%s\n' "$out" | grep -F -e 'warpvisd@' || true)"
    if [ -n "$ours" ]; then
      fail "systemd-analyze verify complained:"
      echo "$ours"
    else
      ok "systemd-analyze verify warpvisd@0.service: no complaints ($(systemd-analyze --version | sed -n 1p))"
    fi
  fi
else
  echo "check_systemd: note: systemd-analyze not installed; only the static checks run"
fi

# --- 2. static checks of the unit -----------------------------------------------------------
# The value of KEY in [Service] (last assignment wins, as in systemd).
service_key() {
  awk -v key="$1" '
    /^\[/ { in_service = ($0 == "[Service]") }
    in_service && index($0, key "=") == 1 { value = substr($0, length(key) + 2) }
    END { print value }' "$unit"
}
exec_start="$(service_key ExecStart)"

[ "$(service_key KillSignal)" = "SIGTERM" ] && ok "KillSignal=SIGTERM (drain)" ||
  fail "KillSignal must be SIGTERM: warpvisd drains on SIGTERM"

case " $exec_start " in
  *" --egl-device %i "*) ok "ExecStart passes the instance as --egl-device %i" ;;
  *) fail "ExecStart must pass --egl-device %i (one instance per GPU)" ;;
esac
case " $exec_start " in
  *" --config "*) ok "ExecStart reads the instance's config with --config" ;;
  *) fail "ExecStart must read the instance's settings with --config" ;;
esac
case "$(service_key LoadCredential)" in
  *":/etc/warpvis/%i.toml") ok "LoadCredential hands over /etc/warpvis/%i.toml" ;;
  *) fail "LoadCredential must hand over /etc/warpvis/%i.toml" ;;
esac
case " $exec_start " in
  *" --warp-cache /var/cache/warpvis/"*)
    if [ "$(service_key CacheDirectory)" = "warpvis" ]; then
      ok "shared warp cache in CacheDirectory=warpvis"
    else
      fail "--warp-cache is under /var/cache/warpvis but CacheDirectory is not warpvis"
    fi ;;
  *) fail "ExecStart must put the shared warp cache under /var/cache/warpvis" ;;
esac
# The dynamic UID is shared by name only when every instance has the same User=.
[ "$(service_key User)" = "warpvis" ] && ok "User=warpvis: every instance shares the cache's owner" ||
  fail "User= must be one fixed name (warpvis) so all instances share the dynamic UID"

stop_timeout="$(printf '%s\n' "$exec_start" | sed -n 's/.*--stop-timeout[ =]\([0-9][0-9]*\).*/\1/p')"
stop_timeout="${stop_timeout:-5}" # warpvisd's default
drain_seconds="$(printf '%s\n' "$exec_start" | sed -n 's/.*--drain-seconds[ =]\([0-9][0-9]*\).*/\1/p')"
drain_seconds="${drain_seconds:-10}" # warpvisd's default
timeout_stop="$(service_key TimeoutStopSec)"
if ! [[ "$timeout_stop" =~ ^[0-9]+s?$ ]]; then
  fail "TimeoutStopSec='$timeout_stop' is not a plain number of seconds"
elif [ "${timeout_stop%s}" -le $((drain_seconds + stop_timeout)) ]; then
  fail "TimeoutStopSec=$timeout_stop must exceed --drain-seconds $drain_seconds + --stop-timeout $stop_timeout (drain would be SIGKILLed)"
else
  ok "TimeoutStopSec=$timeout_stop > --drain-seconds $drain_seconds + --stop-timeout $stop_timeout"
fi

# EGL needs the GPU's device nodes: nothing may hide them.
if grep -Eq '^(PrivateDevices=(yes|true|1|on)|DevicePolicy=(closed|strict))' "$unit"; then
  fail "PrivateDevices=yes / DevicePolicy=closed|strict hides /dev/dri and /dev/nvidia* from EGL"
else
  ok "device nodes stay visible (no PrivateDevices, no DevicePolicy=closed|strict)"
fi
if grep -Eq '^MemoryDenyWriteExecute=(yes|true|1|on)' "$unit"; then
  fail "MemoryDenyWriteExecute=yes breaks llvmpipe's and NVIDIA's shader compilers"
fi
for key in ProtectSystem=strict NoNewPrivileges=yes PrivateTmp=yes ProtectHome=yes; do
  [ "$(service_key "${key%%=*}")" = "${key#*=}" ] && ok "$key" || fail "hardening: $key missing"
done

# --- 3. the example instance config ---------------------------------------------------------
python=/usr/bin/python3
[ -x "$python" ] || python="$(command -v python3 || true)"
if [ -z "$python" ]; then
  fail "no python3 to parse $toml"
else
  known=""
  if [ -n "$warpvisd" ]; then
    # Long option names from --help, e.g. "  --data-root TEXT ..." -> data-root.
    known="$("$warpvisd" --help | sed -n 's/^ *\(-[a-zA-Z],\)\{0,1\}--\([a-z0-9-]*\).*/\2/p' | tr '\n' ' ')"
  fi
  if "$python" - "$toml" "$known" <<'PY'; then
import sys, tomllib
path, known = sys.argv[1], set(sys.argv[2].split())
with open(path, "rb") as f:
    try:
        cfg = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        sys.exit(f"check_systemd: FAIL: {path}: not TOML: {e}")
bad = 0
for key in sorted(set(cfg) & {"egl-device", "warp-cache", "stop-timeout", "drain-seconds"}):
    print(f"check_systemd: FAIL: {path}: '{key}' is set by the unit; the file must not set it")
    bad += 1
if known:
    for key in sorted(set(cfg) - known):
        print(f"check_systemd: FAIL: {path}: '{key}' is not a warpvisd option")
        bad += 1
for key in ("port", "token", "bind"):
    if key not in cfg:
        print(f"check_systemd: FAIL: {path}: '{key}' missing (each instance needs its own port, and a token off loopback)")
        bad += 1
sys.exit(1 if bad else 0)
PY
    ok "0.toml parses; keys $([ -n "$known" ] && echo "are warpvisd options" || echo "not compared (no warpvisd binary given)")"
  else
    failures=$((failures + 1))
  fi
fi

if [ "$failures" -ne 0 ]; then
  echo "check_systemd: $failures failure(s)"
  exit 1
fi
echo "check_systemd: PASS"
