#!/usr/bin/env bash
# ctest entry of the Python client tests (tests/python/tests.cmake):
#   run_tests.sh SERVER_BINARY MODULE...
# Picks the first interpreter that has grpc and numpy (Debian's python3-grpcio and
# python3-numpy live in /usr/bin/python3's path; a python3 earlier in PATH, e.g. a pyenv one,
# may lack them), exports REMESH_SERVER for the tests and runs the unittest modules.
# Exit 77 (ctest SKIP_RETURN_CODE) when no interpreter has them.
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
export REMESH_SERVER=$1
shift
PY=
for cand in "${REMESH_PYTHON:-}" python3 /usr/bin/python3; do
  [[ -n $cand ]] || continue
  command -v "$cand" >/dev/null 2>&1 || continue
  if "$cand" -c 'import grpc, google.protobuf, numpy' >/dev/null 2>&1; then PY=$cand; break; fi
done
if [[ -z $PY ]]; then
  echo "skip: no python3 with the grpc, protobuf and numpy modules (python3-grpcio python3-protobuf python3-numpy)"
  exit 77
fi
echo "python: $PY ($("$PY" -c 'import sys, grpc, numpy; print(sys.version.split()[0], "grpcio", grpc.__version__, "numpy", numpy.__version__)'))"
exec "$PY" "$HERE/run.py" "$@"
