#!/usr/bin/env bash
# ThreadSanitizer over the threaded parts (the `tsan` preset: -O1 with line tables): the
# dataset store and the frame scheduler (reader, builder, render and encoder threads), the whole
# daemon in-process on the GL context (network, render, reader, builder, encoders), the
# Prefetcher and the step sources, the HTTP/WebSocket service, the encoder pool, and the warp
# cache shared between processes (FileLock, two caches building one key at once). Any report
# fails the run (halt_on_error; tests/tsan.supp holds the known false positives). CI runs it.
#   scripts/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$(nproc)" --target warpvis_store_tests warpvis_daemon_tests warpvis_stream_tests \
  warpvis_service_tests warpvis_encode_tests warpvis_core_tests warpvis_warp_tests
WARPVIS_REQUIRE_GL=1 ctest --preset tsan -j "$(nproc)" \
  -R 'Daemon|Scheduler|Store|Prefetch|Encoder|WebSocket|Http|StepSource|Moving|Banded|FileLock|WarpCache'
