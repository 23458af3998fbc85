#!/usr/bin/env bash
# Fuzzing (docs/STYLE.md §4 item 15): configures build-fuzz (clang, libFuzzer, ASan+UBSan), builds
# the fuzz targets, writes seed corpora (fuzz_seed: generated meshes + trimmed real meshes in
# every format, and the glTF corpus tests/data/gltf) and runs each target for FUZZ_SECONDS (default 30) with -max_total_time.
# Prints executions and crashes per target; exits non-zero if any target crashed (the
# reproducers of this run are left in build-fuzz/fuzz-artifacts/<target>/).
#   FUZZ_SECONDS=30          seconds per target
#   FUZZ_SEED=1              libFuzzer's seed (fixed by default, so that a CI run on the same
#                            commit mutates the same way; 0 = random, for exploration runs)
#   FUZZ_TARGETS="a b"       subset (default: all built targets)
#   FUZZ_JOBS=2              build parallelism
#   FUZZ_MAX_LEN=65536       largest input libFuzzer generates (inputs above 1 MiB are ignored)
#   FUZZ_BUILD=build-fuzz    build folder
#   FUZZ_NO_BUILD=1          skip configure/build (targets already in $FUZZ_BUILD/bin)
#   FUZZ_KEEP_GOING=1        libFuzzer fork mode (-fork=1 -ignore_crashes/timeouts/ooms): keep
#                            fuzzing after a crash, so one known defect does not hide others
#   FUZZ_SERVICE=0           configure without the service (no gRPC/protobuf): the six core
#                            targets only; default 1 adds job_spec_fuzz (wire bytes -> job spec)
# clang++ and libFuzzer come from Debian's clang and libclang-rt-14-dev; when they are missing
# and this runs as root, they are installed with apt-get.
# Reproduce a crash: build-fuzz/bin/<target> build-fuzz/fuzz-artifacts/<target>/crash-*
set -uo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${FUZZ_SECONDS:-30}
JOBS=${FUZZ_JOBS:-2}
MAX_LEN=${FUZZ_MAX_LEN:-65536}
BUILD=${FUZZ_BUILD:-build-fuzz}
SERVICE=${FUZZ_SERVICE:-1}
ALL_TARGETS="obj_fuzz draco_fuzz glb_fuzz openmesh_fuzz job_options_fuzz pipeline_fuzz"
[ "$SERVICE" = 1 ] && ALL_TARGETS="$ALL_TARGETS job_spec_fuzz"
CXX_BIN=${FUZZ_CXX:-clang++}
if ! command -v "$CXX_BIN" >/dev/null && [ "$(id -u)" -eq 0 ] && [ -z "${FUZZ_CXX:-}" ]; then
  echo "fuzz.sh: installing clang and libclang-rt-14-dev from Debian"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev \
    >/dev/null 2>&1 || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null; }
fi
command -v "$CXX_BIN" >/dev/null || { echo "fuzz.sh: $CXX_BIN not found (apt-get install -y clang libclang-rt-14-dev)" >&2; exit 2; }

TARGETS=${FUZZ_TARGETS:-$ALL_TARGETS}
t0=$(date +%s)
if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
cmake -S . -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX_BIN" \
  -DREMESH_BUILD_SERVICE="$([ "$SERVICE" = 1 ] && echo ON || echo OFF)" -DREMESH_BUILD_TESTS=ON \
  -DREMESH_BUILD_BENCH=OFF -DREMESH_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO= \
  "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1" \
  >/dev/null || exit 2
cmake --build "$BUILD" -j"$JOBS" --target fuzz_seed $TARGETS || exit 2
echo "fuzz.sh: build took $(( $(date +%s) - t0 )) s"
fi

SEEDS="$BUILD/fuzz-seeds"
rm -rf "$SEEDS"
"$BUILD/bin/fuzz_seed" "$SEEDS" "tests/data" >/dev/null || exit 2

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
total_execs=0
printf '\n%-18s %12s %8s  %s\n' target executions crashes result
summary=""
for t in $TARGETS; do
  case $t in
    obj_fuzz) seed=obj ;; draco_fuzz) seed=draco ;; glb_fuzz) seed=glb ;; openmesh_fuzz) seed=openmesh ;;
    job_options_fuzz) seed=job_options ;; pipeline_fuzz) seed=pipeline ;;
    job_spec_fuzz) seed=job_spec ;; *) seed=$t ;;
  esac
  corpus="$BUILD/fuzz-corpus/$t"
  artifacts="$BUILD/fuzz-artifacts/$t"
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  log="$BUILD/fuzz-$t.log"
  keep=()
  [ "${FUZZ_KEEP_GOING:-0}" = 1 ] && keep=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  "$BUILD/bin/$t" "$corpus" "$SEEDS/$seed" "${keep[@]}" -max_total_time="$SECONDS_PER_TARGET" \
    -seed="${FUZZ_SEED:-1}" -max_len="$MAX_LEN" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1
  rc=$?
  execs=$(grep -a 'stat::number_of_executed_units' "$log" | tail -1 | awk '{print $2}')
  if [ -z "$execs" ]; then  # a crash stops libFuzzer before its final stats; fork mode has none
    execs=$(grep -aoE '^#[0-9]+' "$log" | tail -1 | tr -d '#')
  fi
  execs=${execs:-0}
  crashes=$(find "$artifacts" -type f | wc -l)
  result=ok
  if [ $rc -ne 0 ]; then
    result="FAILED (rc $rc): $(grep -aE 'ERROR: (AddressSanitizer|libFuzzer|UndefinedBehaviorSanitizer)|FUZZ INVARIANT|runtime error|untyped exception' "$log" | head -2 | tr '\n' ' ')"
    status=1
    [ "$crashes" -eq 0 ] && crashes=1
  fi
  total_execs=$((total_execs + execs))
  printf '%-18s %12s %8s  %s\n' "$t" "$execs" "$crashes" "$result"
done
echo "fuzz.sh: total executions $total_execs in $(( $(date +%s) - t0 )) s; logs $BUILD/fuzz-*.log"
exit $status
