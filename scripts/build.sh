#!/usr/bin/env bash
# Configures and builds stereotoon (Release, Ninja) into ${BUILD_DIR:-build}.
# TARGETS (space-separated) limits the build, e.g. TARGETS=stereotoon for the main job.
# Where ccache is installed it is used as the compiler launcher (paths relative to the
# checkout's parent, so several checkouts share one cache); CCACHE=0 turns it off.
# UNITY=1 configures a unity build of the stage libraries and the CLI (STEREOTOON_UNITY_BUILD:
# a fresh build in about half the compile time; README command 1 sets it), UNITY=0 turns it
# off; unset, the build directory keeps its setting (OFF in a new one).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
LAUNCHER=()
if [ "${CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(cd .. && pwd)}
  export CCACHE_NOHASHDIR=1
  LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
UNITY_ARG=()
if [ -n "${UNITY:-}" ]; then
  if [ "$UNITY" != 0 ]; then UNITY_ARG=(-DSTEREOTOON_UNITY_BUILD=ON); else UNITY_ARG=(-DSTEREOTOON_UNITY_BUILD=OFF); fi
fi
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" "${UNITY_ARG[@]}" ${CMAKE_ARGS:-} >/dev/null
if [ -n "${TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$BUILD_DIR" -j "$JOBS" --target $TARGETS
else
  cmake --build "$BUILD_DIR" -j "$JOBS"
fi
