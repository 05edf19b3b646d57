#!/usr/bin/env bash
# Installs every Debian 12 package stereotoon needs to build and test, if it is missing.
# Idempotent: a second run installs nothing. Retries while the apt/dpkg lock is held.
# chromium: the web viewer's browser test (tests/web, headless through playwright-core).
# libgif-dev: animated GIF previews (render --frames).
# libjpeg62-turbo-dev: JPEG base-colour textures of glTF assets (the renderers' albedo).
# libssl-dev: SHA-256 (libcrypto) for the bake cache's keys and entry checks.
# python3: scripts/readme-figures.py (the main job's README figures) and the bench scripts.
# ccache: optional compiler cache (scripts/build.sh uses it when present).
# libtinygltf-dev, libstb-dev: the glTF reader (docs/dependencies.md).
# libopencv-calib3d-dev: the stereo-matcher depth model (StereoSGBM).
# assimp-testmodels: Khronos glTF sample files used as test data only.
# bazel-bootstrap, nginx-light, strace: the Bazel rules' example workspace, its remote-cache test
# and that test's undeclared-read check.
# Usage: scripts/install-deps.sh [--with-bench]   (--with-bench: also OpenCV, which only the
# EDT benchmark uses as a reference)
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenmesh-dev
  libceres-dev libgoogle-glog-dev libgflags-dev
  libosmesa6-dev
  libdraco-dev
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev zlib1g-dev libgif-dev libjpeg62-turbo-dev
  libssl-dev python3
  clang libclang-rt-14-dev
  chromium
  ccache
  libtinygltf-dev libstb-dev
  libopencv-calib3d-dev
  assimp-testmodels
  bazel-bootstrap nginx-light strace
)
if [ "${1:-}" = "--with-bench" ]; then PKGS+=(libopencv-dev); fi

# Node.js with npm (for the glTF checks in tests/npm): the machine may already have a
# Node.js that bundles npm (e.g. NodeSource's), which conflicts with Debian's npm package,
# so Debian's are installed only when no npm is found at all.
if ! command -v npm >/dev/null 2>&1; then PKGS+=(nodejs npm); fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

retry() {
  local n=0
  until "$@"; do
    n=$((n + 1))
    if [ $n -ge 30 ]; then echo "install-deps: giving up after $n tries: $*" >&2; return 1; fi
    echo "install-deps: apt busy or failed (try $n), retrying in 10 s" >&2
    sleep 10
  done
}

echo "install-deps: installing ${missing[*]}"
retry $SUDO apt-get -o DPkg::Lock::Timeout=120 update -q
retry $SUDO apt-get -o DPkg::Lock::Timeout=120 install -y -q --no-install-recommends "${missing[@]}"
