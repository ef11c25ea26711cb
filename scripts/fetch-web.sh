#!/usr/bin/env bash
# Fetches what the live viewer's page (web/) needs from the npm registry: three.js, and
# playwright-core for its headless-browser test, at the versions and sha512 checksums that
# web/package-lock.json pins (npm ci checks them). Idempotent: quiet when they are in place.
# Usage: scripts/fetch-web.sh [--force]
# npm's download cache is ${PERCEPT_CACHE_DIR:-~/.cache/percept}/npm-cache.
set -euo pipefail
cd "$(dirname "$0")/../web"
installed() {
  node -e '
    const lock = require("./package-lock.json").packages;
    for (const [path, p] of Object.entries(lock)) {
      if (!path) continue;
      const have = require("./" + path + "/package.json").version;
      if (have !== p.version) process.exit(1);
    }' 2>/dev/null
}
if [ "${1:-}" != "--force" ] && command -v node >/dev/null 2>&1 && installed; then exit 0; fi
if ! command -v npm >/dev/null 2>&1; then
  echo "fetch-web: npm is needed to fetch three.js (Debian: apt-get install npm)" >&2
  exit 1
fi
cache=${PERCEPT_CACHE_DIR:-$HOME/.cache/percept}/npm-cache
mkdir -p "$cache"
if ! npm ci --ignore-scripts --no-audit --no-fund --cache "$cache" >"$cache/npm-ci.log" 2>&1; then
  tail -n 20 "$cache/npm-ci.log" >&2
  echo "fetch-web: 'npm ci' in web/ failed (no access to the npm registry, or a checksum mismatch)" >&2
  exit 1
fi
echo "fetch-web: three.js $(node -p 'require("./node_modules/three/package.json").version') and playwright-core are in web/node_modules"
