#!/usr/bin/env bash
# Installs every Debian 12 package the project needs; skips apt when all are present.
#   scripts/deps.sh          what building and running need
#   scripts/deps.sh --test   also what only the tests need: tetgen (the volume-mesher hand-off
#                            of tests/pipeline/real_meshes_test.cpp), chromium (headless, for the report
#                            test, tests/report/) -- scripts/test.sh passes it; node and npm
#                            (Debian's, where none is on PATH) and the pinned glTF tools of
#                            tests/tools/gltf (tests/tools/gltf/install.sh)
set -euo pipefail
PKGS=(g++ cmake make pkg-config
      libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
      libeigen3-dev libopenmesh-dev libdraco-dev libtinygltf-dev nlohmann-json3-dev draco
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev python3-yaml libjs-three
      python3-grpcio python3-grpc-tools python3-numpy python3-pip python3-setuptools python3-venv)
[[ ${1:-} == --test ]] && PKGS+=(chromium tetgen)
GLTF_TOOLS=""
if [[ ${1:-} == --test ]]; then
  command -v node >/dev/null || PKGS+=(nodejs)
  command -v npm >/dev/null || PKGS+=(npm)
  GLTF_TOOLS="$(dirname "$0")/../tests/tools/gltf/install.sh"
fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "deps: all ${#PKGS[@]} packages present"
  [[ -z $GLTF_TOOLS ]] || "$GLTF_TOOLS"
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
[[ -z $GLTF_TOOLS ]] || "$GLTF_TOOLS"
