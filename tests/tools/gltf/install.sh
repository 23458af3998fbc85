#!/usr/bin/env bash
# Installs the pinned glTF tools of tests/tools/gltf (package-lock.json) into its node_modules;
# does nothing when node_modules was installed from the same lock file (a stamp file keeps the
# lock file's hash). Needs node and npm (scripts/deps.sh --test installs them).
#   tests/tools/gltf/install.sh
set -euo pipefail
cd "$(dirname "$0")"
for tool in node npm; do
  command -v "$tool" >/dev/null || { echo "gltf tools: '$tool' not found (install Debian's nodejs and npm: scripts/deps.sh --test)" >&2; exit 1; }
done
STAMP=node_modules/.remesh-lock.sha256
want=$(sha256sum package-lock.json | cut -d' ' -f1)
if [[ -f $STAMP && $(cat "$STAMP") == "$want" ]]; then
  echo "gltf tools: node_modules up to date"
  exit 0
fi
echo "gltf tools: npm ci in tests/tools/gltf"
npm ci --no-audit --no-fund
echo "$want" > "$STAMP"
