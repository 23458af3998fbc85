#!/usr/bin/env bash
# Sanitizer runs (docs/STYLE.md §4 item 14): ASan+UBSan over the test suite (`cmake --preset asan`,
# build-asan) and TSan over the multi-threaded service tests (`cmake --preset tsan`,
# build-tsan). Prints the time of each phase.
#   scripts/sanitize.sh [asan|tsan|all]    (default all)
#   SANITIZE_JOBS=2                        build and ctest parallelism
#   ASAN_TESTS=REGEX                       ctest -R filter for the asan run (default: every test;
#                                          "fast" = the unit tests, without the convergence
#                                          and figure studies (Table 1, Fig. 1, Fig. 4's folded
#                                          ellipsoid, Fig. 5, the input-surface accuracy
#                                          studies: 290 s under ASan), service, cli, container,
#                                          deploy, report-rendering and GLB interop tests, and
#                                          the smooth-field convergence of attributes)
#   ASAN_BUILD=DIR                         use this already configured ASan+UBSan build instead
#                                          of the asan preset (CI: build-fuzz, which
#                                          scripts/fuzz.sh configures with clang, ASan+UBSan
#                                          and the service, so the core is compiled once)
#   ASAN_TARGETS="t1 t2"                   build only these targets (default: all); ctest then
#                                          runs only the tests of the built test targets
#                                          (<target>.* and <target>_*), within ASAN_TESTS
#   TSAN_EXCLUDE=REGEX                     ctest -E for the tsan run (default: the 100 MB mesh
#                                          end to end, 72 s under TSan, data path only; "" = none)
#   TSAN_TESTS=REGEX                       default: util_test and the service-level tests (service_test,
#                                          cli_test, reliability_test, load_soak_short)
#   TSAN_TARGETS="..."                     build only these targets (default: all)
# Sanitizer reports fail the run (halt_on_error / abort_on_error); ASan's leak check runs at
# every clean exit, including remesh-server's after SIGTERM (load_soak_short checks exit 0).
set -uo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
JOBS=${SANITIZE_JOBS:-2}
status=0
now() { date +%s; }
phase() { echo "sanitize.sh: $1 took $(( $(now) - $2 )) s"; }
# ctest -R regex of the tests that the test targets among "$@" register (gtest: <target>.*;
# add_test: <target>_*); "" when none of them is a test target.
tests_of_targets() {
  local t r=""
  for t in "$@"; do
    case $t in *_test|load_soak) r="${r:+$r|}$t" ;; esac
  done
  [ -n "$r" ] && echo "^($r)([._]|\$)"
}

run_asan() {
  local t0 t dir=${ASAN_BUILD:-build-asan}
  t0=$(now)
  if [ -n "${ASAN_BUILD:-}" ]; then
    [ -f "$dir/CMakeCache.txt" ] || { echo "sanitize.sh: ASAN_BUILD=$dir is not configured" >&2; return 2; }
    grep -q 'fsanitize=[^ ]*address' "$dir/CMakeCache.txt" \
      || { echo "sanitize.sh: $dir is not an ASan build" >&2; return 2; }
  else
    cmake --preset asan >/dev/null || return 2
  fi
  t=$(now)
  if [ -n "${ASAN_TARGETS:-}" ]; then
    cmake --build "$dir" -j"$JOBS" --target ${ASAN_TARGETS} || return 2
  else
    cmake --build "$dir" -j"$JOBS" || return 2
  fi
  phase "asan build" "$t"
  local filter=${ASAN_TESTS:-}
  [ "$filter" = fast ] && filter='' && set -- -E '(convergence|table1|fig1|fig5|Fig4\.UntangleFoldedEllipsoid|InputSurface|AttributeTransfer\.SmoothFields|service_test|cli_test|container|deploy|report_render|glb_interop)'
  if [ -z "$filter" ] && [ -n "${ASAN_TARGETS:-}" ]; then
    # shellcheck disable=SC2086
    filter=$(tests_of_targets ${ASAN_TARGETS})
    [ -z "$filter" ] && { echo "sanitize.sh: ASAN_TARGETS has no test target" >&2; return 2; }
  fi
  t=$(now)
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    ctest --test-dir "$dir" --output-on-failure -j"$JOBS" ${filter:+-R "$filter"} "$@" || status=1
  phase "asan ctest" "$t"
  phase "asan total" "$t0"
}

run_tsan() {
  local t0 t
  t0=$(now)
  cmake --preset tsan >/dev/null || return 2
  t=$(now)
  if [ -n "${TSAN_TARGETS:-}" ]; then
    cmake --build build-tsan -j"$JOBS" --target ${TSAN_TARGETS} || return 2
  else
    cmake --build build-tsan -j"$JOBS" || return 2
  fi
  phase "tsan build" "$t"
  t=$(now)
  local supp=tests/fuzz/tsan.supp
  # history_size=7: the deepest history, so that the earlier access's stack is restored and
  # matched against the suppressions (gRPC threads).
  # ignore_noninstrumented_modules=1: memcpy/memmove/recv... called from a library that is not
  # built with TSan (libstdc++, protobuf, gRPC) touch no shadow memory. Without it, the copy of
  # each 64 KB mesh_chunk out of gRPC's buffers (protobuf's parse, through libstdc++) is a race
  # on every word that TSan sees, and each one, even suppressed, is looked up in a list that
  # grows for the life of the server: the 7 MB upload of HostileServer's million-corner face
  # then took over 120 s in a CI run (and in every run here without the suppressions; with
  # the flag and no suppressions: 0.07 s, no report). Races in our own code are still found.
  TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:history_size=7:second_deadlock_stack=1:ignore_noninstrumented_modules=1${supp:+:suppressions=$PWD/$supp}} \
    ctest --test-dir build-tsan --output-on-failure -j"$JOBS" \
      -R "${TSAN_TESTS:-^(service_test\.|cli_test\$|reliability_test\.|load_soak_short\$|util_test\.)}" \
      -E "${TSAN_EXCLUDE-MeshOver100MBEndToEnd}" || status=1
  phase "tsan ctest" "$t"
  phase "tsan total" "$t0"
}

case $what in
  asan) run_asan || status=$? ;;
  tsan) run_tsan || status=$? ;;
  all) run_asan || status=$?; run_tsan || status=$? ;;
  *) echo "usage: $0 [asan|tsan|all]" >&2; exit 2 ;;
esac
exit $status
