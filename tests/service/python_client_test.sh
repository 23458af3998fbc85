#!/usr/bin/env bash
# Starts remesh-server on 127.0.0.1:0 (--port-file) and runs the independent Python client
# (python_client.py) against it; then stops the server with SIGTERM and expects exit 0.
# Exit 77 (ctest SKIP_RETURN_CODE) when no python3 has the grpc and grpc_tools modules.
# Usage: python_client_test.sh BIN_DIR WORK_DIR CLIENT_SCRIPT
set -uo pipefail
BIN=$(cd "$1" && pwd)
WORK=$2
SCRIPT=$(cd "$(dirname "$3")" && pwd)/$(basename "$3")
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK" || exit 1

# The first interpreter that has both modules (Debian's are in /usr/bin/python3's path; a
# python3 earlier in PATH, e.g. a pyenv one, may lack them).
PY=
for cand in "${REMESH_PYTHON:-}" python3 /usr/bin/python3; do
  [[ -n $cand ]] || continue
  command -v "$cand" >/dev/null 2>&1 || continue
  if "$cand" -c 'import grpc, grpc_tools' >/dev/null 2>&1; then PY=$cand; break; fi
done
if [[ -z $PY ]]; then
  echo "skip: no python3 with the grpc and grpc_tools modules (python3-grpcio python3-grpc-tools)"
  exit 77
fi

SERVER_PID=
cleanup() { [[ -n $SERVER_PID ]] && kill -9 "$SERVER_PID" 2>/dev/null; }
trap cleanup EXIT

"$BIN/remesh-server" --listen 127.0.0.1:0 --port-file port --workers 2 --drain-timeout 5 \
  2>server.log &
SERVER_PID=$!
for _ in $(seq 1 600); do
  [[ -s port ]] && break
  kill -0 "$SERVER_PID" 2>/dev/null || break
  sleep 0.05
done
if [[ ! -s port ]]; then
  echo "FAIL: the server did not write its port file: $(cat server.log)"
  exit 1
fi
ADDR=127.0.0.1:$(cat port)
echo "server on $ADDR; client: $PY $("$PY" -c 'import grpc; print("grpcio", grpc.__version__)')"

"$PY" "$SCRIPT" "$ADDR" --timeout 120
rc=$?
kill -TERM "$SERVER_PID"
wait "$SERVER_PID"
src=$?
SERVER_PID=
[[ $rc -eq 77 ]] && exit 77
if [[ $rc -ne 0 ]]; then
  echo "FAIL: python_client.py exit $rc; server log:"
  tail -n 5 server.log
  exit 1
fi
if [[ $src -ne 0 ]]; then
  echo "FAIL: server exit $src on SIGTERM: $(tail -n 3 server.log)"
  exit 1
fi
grep -q 'python_client.py' server.log || { echo "FAIL: no server log line with the client tag"; exit 1; }
echo "python client test passed"
