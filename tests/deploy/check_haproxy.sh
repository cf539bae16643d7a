#!/usr/bin/env bash
# Checks deploy/haproxy/*.cfg with `haproxy -c` (parses everything, resolves nothing, starts
# nothing), twice per file: with every environment variable set, as a deployment would, and with
# none set, so the ${NAME-default} defaults are checked too. Then makes sure a bad value in an
# environment variable is caught, so a passing check means the variables were really read.
# Exit 77 (skipped) when haproxy is not installed.
#   tests/deploy/check_haproxy.sh [HAPROXY]
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
deploy="$here/../../deploy/haproxy"
haproxy="${1:-$(command -v haproxy || true)}"
if [ -z "$haproxy" ] || [ ! -x "$haproxy" ]; then
  echo "check_haproxy: SKIP: haproxy is not installed (apt-get install haproxy)"
  exit 77
fi
version="$("$haproxy" -v 2>&1)"
echo "check_haproxy: ${version%%$'\n'*}"

vars=(WARPVIS_PROXY_BIND WARPVIS_DAEMON_1 WARPVIS_DAEMON_2 WARPVIS_DAEMON_3 WARPVIS_CHECK_INTER
  WARPVIS_CHECK_FALL WARPVIS_CHECK_RISE WARPVIS_TUNNEL_TIMEOUT WARPVIS_STATS_BIND
  WARPVIS_DNS_SERVER WARPVIS_SERVICE_FQDN WARPVIS_DAEMON_PORT WARPVIS_MAX_DAEMONS)
# The defaults case must not see whatever the caller's environment holds.
for v in "${vars[@]}"; do unset "$v"; done

check() { # label file [VAR=value ...]
  local label="$1" file="$2"
  shift 2
  local out
  if ! out="$(env "$@" "$haproxy" -c -f "$file" 2>&1)"; then
    echo "check_haproxy: FAIL: $(basename "$file") ($label):"
    echo "$out"
    exit 1
  fi
  echo "check_haproxy: ok: $(basename "$file") ($label)"
}

all_set=(WARPVIS_PROXY_BIND=127.0.0.1:18080 WARPVIS_DAEMON_1=10.0.0.1:8081
  WARPVIS_DAEMON_2=10.0.0.2:8081 WARPVIS_DAEMON_3=10.0.0.3:8081 WARPVIS_CHECK_INTER=200ms
  WARPVIS_CHECK_FALL=1 WARPVIS_CHECK_RISE=1 WARPVIS_TUNNEL_TIMEOUT=10m
  WARPVIS_STATS_BIND=127.0.0.1:18404 WARPVIS_DNS_SERVER=127.0.0.1:53
  WARPVIS_SERVICE_FQDN=warpvisd.test.svc.cluster.local WARPVIS_DAEMON_PORT=8081
  WARPVIS_MAX_DAEMONS=3)

for cfg in "$deploy/haproxy.cfg" "$deploy/haproxy-dns.cfg"; do
  check "environment set" "$cfg" "${all_set[@]}"
  check "defaults" "$cfg"
done

# Negative controls: a value HAProxy must refuse. If these passed, the variables would not be
# reaching the lines they are meant for.
negative() { # file VAR=value
  if env "$2" "$haproxy" -c -f "$1" >/dev/null 2>&1; then
    echo "check_haproxy: FAIL: $(basename "$1") accepted $2; is the variable used?"
    exit 1
  fi
  echo "check_haproxy: ok: $(basename "$1") refuses $2"
}
negative "$deploy/haproxy.cfg" WARPVIS_CHECK_INTER=soon
negative "$deploy/haproxy.cfg" WARPVIS_CHECK_FALL=x
negative "$deploy/haproxy.cfg" WARPVIS_CHECK_RISE=x
negative "$deploy/haproxy.cfg" WARPVIS_TUNNEL_TIMEOUT=forever
negative "$deploy/haproxy.cfg" WARPVIS_DAEMON_1=
negative "$deploy/haproxy.cfg" WARPVIS_DAEMON_2=
negative "$deploy/haproxy.cfg" WARPVIS_DAEMON_3=
negative "$deploy/haproxy.cfg" WARPVIS_PROXY_BIND=
negative "$deploy/haproxy-dns.cfg" WARPVIS_MAX_DAEMONS=many
echo "check_haproxy: PASS"
