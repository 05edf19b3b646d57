#!/usr/bin/env bash
# Installs the npm packages the bake checks use (tests/npm: gltf-validator,
# @gltf-transform/core + extensions, draco3dgltf, draco3d) exactly as the committed
# package-lock.json pins them. Idempotent: does nothing when node_modules matches the lock.
# Needs node >= 18 and npm (Debian 12: the nodejs and npm packages, or NodeSource).
set -euo pipefail
cd "$(dirname "$0")/../tests/npm"
if ! command -v npm >/dev/null 2>&1; then
  echo "install-npm: npm not found; install Node.js >= 18 with npm (tests/bake need it)" >&2
  exit 1
fi
# npm ls fails when a locked package is missing or at another version.
if [ node_modules/.package-lock.json -nt package-lock.json ] && npm ls --all >/dev/null 2>&1; then
  echo "install-npm: tests/npm/node_modules up to date"
  exit 0
fi
npm ci --no-audit --no-fund
