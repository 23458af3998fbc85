#!/usr/bin/env bash
# Release build into build/ (binaries in build/bin/). Extra args go to cmake --build.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build build -j"$(nproc)" "$@"
