#!/usr/bin/env bash
# Installs the npm packages exactly as the committed package-lock.json files pin them:
# - tests/npm: what the bake checks use (gltf-validator, @gltf-transform/core + extensions,
#   draco3dgltf, draco3d);
# - web: the viewer's three.js and, for tests/web, playwright-core (no browser download:
#   the tests drive Debian's chromium).
# Idempotent: does nothing for a folder whose node_modules matches its lock.
# Needs node >= 18 and npm (Debian 12: the nodejs and npm packages, or NodeSource).
set -euo pipefail
HERE="$(cd "$(dirname "$0")/.." && pwd)"
if ! command -v npm >/dev/null 2>&1; then
  echo "install-npm: npm not found; install Node.js >= 18 with npm (tests/bake and web/ need it)" >&2
  exit 1
fi
install_locked() {
  local dir=$1
  cd "$HERE/$dir"
  # npm ls fails when a locked package is missing or at another version.
  if [ node_modules/.package-lock.json -nt package-lock.json ] && npm ls --all >/dev/null 2>&1; then
    echo "install-npm: $dir/node_modules up to date"
    return 0
  fi
  # playwright-core never downloads a browser; the variable keeps any other package's
  # install script from trying.
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
}
install_locked tests/npm
install_locked web
