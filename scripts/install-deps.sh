#!/usr/bin/env bash
# Installs, from Debian 12's archive, everything warpvis needs to build, test and benchmark.
# Idempotent: does nothing (and needs no network) when every package is present. Runs as root
# without sudo; as another user it uses `sudo -n` when allowed, and otherwise prints the exact
# command to run.
#
#   scripts/install-deps.sh            # what warpvis needs
#   scripts/install-deps.sh --peers    # also what the VTK peer benchmark needs
#                                      # (bench/peers-side-by-side.sh: Debian's VTK 9.1 for
#                                      # /usr/bin/python3, numpy, Xvfb for its GLX-only build)
set -euo pipefail

peers=0
for arg in "$@"; do
  case "$arg" in
    --peers) peers=1 ;;
    -h | --help)
      sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "install-deps: unknown option '$arg' (expected --peers)" >&2
      exit 2
      ;;
  esac
done

packages=(
  # toolchain
  cmake g++ make pkg-config
  # libraries named by the product card
  libboost1.81-dev          # Beast + Asio (>= 1.81; Debian's default libboost-dev is 1.74)
  libegl-dev libgl-dev      # EGL + OpenGL headers and libglvnd's libEGL/libOpenGL
  libegl-mesa0 libgl1-mesa-dri  # Mesa's EGL vendor and DRI drivers: llvmpipe when there is no GPU
  libglm-dev libturbojpeg0-dev nlohmann-json3-dev
  libcli11-dev              # command-line parsing
  # grid readers (CGNS over HDF5/ADF, VTK XML, compression) and PNG frames
  libcgns-dev libhdf5-dev libpugixml-dev zlib1g-dev libpng-dev
  # scalar bars burned into frames: glyphs and the font they come from
  libfreetype-dev fonts-dejavu-core
  # video frames (H.264 by libx264, VP9 by libvpx) and video files: FFmpeg's libraries
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev glslang-tools curl clang-format
  chromium                  # the web client's browser tests (tests/browser, playwright-core)
  clang libclang-rt-dev     # the fuzz targets (libFuzzer, scripts/fuzz.sh)
  # deploy/ checked offline (tests/deploy): the proxy config, the Kubernetes manifests against
  # the client's models (for /usr/bin/python3), the systemd unit (systemd-analyze)
  haproxy python3-kubernetes python3-yaml systemd
  # parallel in situ: the example simulation over MPI ranks (insitu.mpi_example_GLTest)
  openmpi-bin libopenmpi-dev
)
if [ "$peers" -eq 1 ]; then
  packages+=(
    # the VTK 9.1 peers (bench/peers-side-by-side.sh): Debian's VTK is GLX-only, hence Xvfb
    python3-vtk9 python3-numpy xvfb xauth time
  )
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

# Node.js and npm run the browser tests (playwright-core needs Node >= 18; Debian 12 has 18.20).
# Checked by command, not package: a Node.js installed some other way (e.g. NodeSource's
# package, which bundles npm) is used as it is.
if ! command -v node >/dev/null 2>&1; then missing+=(nodejs); fi
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  run=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  run=(sudo -n)
else
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root:  apt-get update && $cmd" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! "${run[@]}" apt-get update -qq || ! "${run[@]}" $cmd; then
  echo "install-deps: installation failed; run as root:  apt-get update && $cmd" >&2
  exit 1
fi
echo "install-deps: done"
