#!/bin/sh
# remesh-server entrypoint: maps REMESH_* environment variables to flags, then execs the
# server so that it stays PID 1 and receives SIGTERM from `podman stop` / `docker stop` /
# the kubelet directly (the server drains and exits 0).
#
# A flag given on the command line (the image's CMD or `podman run IMAGE --workers 4`)
# wins over its environment variable: the variable is then not passed at all, so no flag is
# ever given twice.
set -eu

has_flag() {  # has_flag --name "$@": is --name (or --name=...) among the arguments?
  flag=$1; shift
  for a in "$@"; do
    case $a in "$flag" | "$flag"=*) return 0 ;; esac
  done
  return 1
}

set_args=""
add() {  # add --flag VALUE "$@": append --flag VALUE unless VALUE is empty or --flag is given.
  flag=$1; value=$2; shift 2
  [ -n "$value" ] || return 0
  if has_flag "$flag" "$@"; then return 0; fi
  # Values never contain newlines; quote them for the eval below.
  q=$(printf '%s' "$value" | sed "s/'/'\\\\''/g")
  set_args="$set_args $flag '$q'"
}

add --listen          "${REMESH_LISTEN:-0.0.0.0:50051}" "$@"
add --health-port     "${REMESH_HEALTH_PORT:-50052}"    "$@"
add --workers         "${REMESH_WORKERS:-}"             "$@"
add --max-queue       "${REMESH_MAX_QUEUE:-}"           "$@"
add --max-mesh-bytes  "${REMESH_MAX_MESH_BYTES:-}"      "$@"
add --max-vertices    "${REMESH_MAX_VERTICES:-}"        "$@"
add --job-memory-limit "${REMESH_JOB_MEMORY_LIMIT:-}"  "$@"
add --job-time-limit  "${REMESH_JOB_TIME_LIMIT:-}"      "$@"
add --tls-cert        "${REMESH_TLS_CERT:-}"            "$@"
add --tls-key         "${REMESH_TLS_KEY:-}"             "$@"
add --auth-token-file "${REMESH_AUTH_TOKEN_FILE:-}"     "$@"
add --port-file       "${REMESH_PORT_FILE:-}"           "$@"
add --max-iterations  "${REMESH_MAX_ITERATIONS:-}"      "$@"
add --max-streams     "${REMESH_MAX_STREAMS:-}"         "$@"
add --drain-timeout   "${REMESH_DRAIN_TIMEOUT:-}"       "$@"
add --shutdown-grace  "${REMESH_SHUTDOWN_GRACE:-}"      "$@"

eval "set -- $set_args \"\$@\""
exec /usr/local/bin/remesh-server "$@"
