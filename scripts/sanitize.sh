#!/usr/bin/env bash
# The sanitizer stages of CI (docs/hardening.md), each in a clean build folder
# of its own, nothing reused from build/:
#   asan  build-asan: AddressSanitizer + UndefinedBehaviorSanitizer (undefined
#         behaviour aborts; without UBSan's null and alignment checks unless
#         CYBERCUE_UBSAN_FULL=1, see build_asan) over the cybercue executable
#         and the tests of kinds unit and integration (tests/CMakeLists.txt),
#         but the longest of them listed in test_asan (CYBERCUE_ASAN_ALL=1:
#         every target and every test);
#   tsan  build-tsan: ThreadSanitizer, only the rt/host tests and the cybercue
#         binary they spawn (ctest -L '^(rt|host)$').
# CYBERCUE_ASAN_KINDS (default "unit integration") and CYBERCUE_TSAN_AREAS
# (default "rt host") narrow the stages: .ci/run sets "unit" and "rt", .ci/run
# --full keeps the defaults.
# Usage: scripts/sanitize.sh [asan|tsan|all]     (default: all)
#        scripts/sanitize.sh asan-build|asan-test|tsan-build|tsan-test
#          (the halves of a stage, which .ci/run overlaps: a build at nice 19
#          while the other stage's tests run)
# Run after scripts/test.sh (which installs the dependencies and the Python
# venv of foreign peers in build/pyenv that the host tests use).
# Sanitizer builds are -O1 -g1 (faster to build, stacks still readable), without
# bench/ and without the Python module (the interpreter is not instrumented).
# Suppressions (scripts/sanitizers/*.supp) cover only code that is not
# cybercue's: each entry says why. A report in cybercue's code is a defect.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
WHAT=${1:-all}
JOBS=$(nproc)
SUPP=$REPO/scripts/sanitizers

case "$WHAT" in
  asan|tsan|all|asan-build|asan-test|tsan-build|tsan-test) ;;
  *) echo "usage: $0 [asan|tsan|all|asan-build|asan-test|tsan-build|tsan-test]" >&2; exit 2 ;;
esac

# The foreign-peer venv that scripts/test.sh made (tests/host/host_test_util.h);
# builds do not need it (and must not race test.sh's install-deps for it).
if [ -z "${CYBERCUE_PYTHON:-}" ] && [[ "$WHAT" != *-build ]]; then
  if [ ! -x "$REPO/build/pyenv/bin/python" ]; then ./scripts/install-deps.sh "$REPO/build"; fi
  export CYBERCUE_PYTHON=$REPO/build/pyenv/bin/python
fi

FLAGS="-O1 -g1 -DNDEBUG"
# What each stage covers (.ci/run sets the fast subset; these defaults are the
# whole stage, .ci/run --full):
ASAN_KINDS=${CYBERCUE_ASAN_KINDS:-unit integration}  # test kinds built and run under ASan+UBSan
TSAN_AREAS=${CYBERCUE_TSAN_AREAS:-rt host}           # test areas built and run under TSan

kind_targets() {  # kind...: the test executables of these kinds, and the cybercue executable
  # when integration tests are among them (tests/<area>/CMakeLists.txt:
  # cybercue_test(<thing>_test KIND <kind> ...))
  local targets=() f area line
  if [[ " $* " == *" integration "* ]]; then targets+=(cybercue); fi
  for f in tests/*/CMakeLists.txt; do
    area=$(basename "$(dirname "$f")")
    while read -r line; do targets+=("${area}_${line}"); done < <(
      sed -nE "s/^[[:space:]]*cybercue_test\(([a-z0-9_]+_test)[[:space:]]+KIND[[:space:]]+($(IFS='|'; echo "$*"))\b.*/\1/p" "$f")
  done
  echo "${targets[@]}"
}
configure() {  # dir sanitizers [checks left out] [unity ON|OFF]
  rm -rf "$1"
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCYBERCUE_UNITY_BUILD="${4:-OFF}" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="$FLAGS" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$FLAGS" \
    -DCYBERCUE_SANITIZE_SKIP="${3:-}" \
    -DCYBERCUE_SANITIZE="$2" -DCYBERCUE_BUILD_BENCH=OFF -DCYBERCUE_BUILD_PYTHON=OFF
}

build_asan() {
  local t0=$SECONDS
  echo "sanitize: asan+ubsan in build-asan"
  # UBSan without its null and alignment checks: with them GCC takes twice as
  # long on the Eigen-heavy files (34.6 s vs 15.6 s for loop_analysis.cpp;
  # docs/hardening.md), the stage's build is CI's longest step, and ASan
  # still reports a null dereference. The fuzz stage (clang) keeps both.
  # CYBERCUE_UBSAN_FULL=1: every UBSan check.
  local skip=null,alignment
  if [ "${CYBERCUE_UBSAN_FULL:-0}" = 1 ]; then skip=; fi
  # Unity batches (CMakeLists.txt): this build is on CI's critical path; the
  # TSan build stays file by file, so CI also compiles the libraries it
  # needs one file at a time (a missing include fails there).
  configure build-asan address,undefined "$skip" ON
  # Only the cybercue executable and the unit and integration tests: the scale
  # tests repeat their code for statistics, and the peer tests add foreign
  # processes (Cyclone DDS, LCM's tools, JSBSim, the cockpit) around the same
  # cybercue code the integration tests drive; both kinds run in the normal
  # stage, and the host's peers under TSan. Measured on a clean clone of 2
  # cores: docs/hardening.md.
  local targets=(--target $(kind_targets $ASAN_KINDS))
  if [ "${CYBERCUE_ASAN_ALL:-0}" = 1 ]; then targets=(); fi
  cmake --build build-asan -j "$JOBS" "${targets[@]}"
  echo "sanitize: asan build took $((SECONDS - t0)) s"
}

test_asan() {
  local t0=$SECONDS
  # new_delete_type_mismatch=0: Fast DDS 2.9 deletes its writers' history
  # through a base of another size (~RTPSWriter, every frame in libfastrtps);
  # ASan cannot suppress that report by library, so the check is off. GCC's
  # -Wdelete-non-virtual-dtor (-Wall) covers cybercue's own classes.
  local asan="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:new_delete_type_mismatch=0"
  export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:print_summary=1"
  local rc=0
  # Left out here, run in the normal stage (scripts/test.sh): the tests that
  # repeat, for statistics or for a whole shipped output, code the rest of the
  # suite already runs under ASan, and that ASan makes 4-13x slower (sum over
  # the tests, measured: 596 of 1284 s of the stage's test time). Each has
  # cheaper tests of the same code in this stage: experiment_unit_test and the
  # rest of experiment_test (the shipped plan is still run, once), tune_cli_test,
  # identify_test. CYBERCUE_ASAN_ALL=1 runs them too.
  local scale='^(experiment_experiment_test\.(ShippedPlan\.(RecordedRunsGiveTheSameSummary|SingleRunVafAtTheSeedsDifficulty)|LowRemnantPlan\.)|cueing_tune_test\.TuneShipped\.|ident_uncertainty_montecarlo_test\.|ident_seed_robustness_test\.)'
  # The package test (label package) builds a consumer against the installed
  # libraries with its own plain flags, which cannot link ASan-built archives;
  # the normal stage runs it.
  local skip=(-E "$scale") kinds="^(${ASAN_KINDS// /|})\$"
  if [ "${CYBERCUE_ASAN_ALL:-0}" = 1 ]; then skip=(); kinds=.; fi
  ASAN_OPTIONS="$asan" \
    ctest --test-dir build-asan --output-on-failure -j "$JOBS" --timeout 600 -L "$kinds" -LE '^(display|package)$' "${skip[@]}" || rc=1
  # The display tests draw with SDL's offscreen driver, whose EGL/Mesa libraries
  # SDL loads and unloads: their leaks (5323 bytes in 255 strdup's and 1608
  # bytes, also for a bare SDL_CreateWindow/SDL_CreateRenderer/SDL_Quit
  # program) come from an unloaded "<unknown module>" and cannot be suppressed
  # by name, so these tests run without leak detection (ASan and UBSan stay on).
  ASAN_OPTIONS="$asan:detect_leaks=0" \
    ctest --test-dir build-asan --output-on-failure -j "$JOBS" --timeout 600 -L "$kinds" -L '^display$' || rc=1
  [ $rc -eq 0 ] || { echo "sanitize: asan tests FAILED" >&2; return 1; }
  echo "sanitize: asan tests took $((SECONDS - t0)) s"
}

build_tsan() {
  local t0=$SECONDS
  echo "sanitize: tsan in build-tsan (tests of: $TSAN_AREAS)"
  configure build-tsan thread
  local targets=() a
  if [[ " $TSAN_AREAS " == *" host "* ]]; then targets+=(cybercue); fi  # the host tests spawn it
  for a in $TSAN_AREAS; do for f in tests/$a/*_test.cpp; do
    local area name
    area=$(basename "$(dirname "$f")"); name=$(basename "$f" .cpp)
    targets+=("${area}_${name}")
  done; done
  cmake --build build-tsan -j "$JOBS" --target "${targets[@]}"
  echo "sanitize: tsan build took $((SECONDS - t0)) s"
}

test_tsan() {
  local t0=$SECONDS
  # host_tick_alloc_test and host_tick_rules_test are left out: they replace
  # the global operator new to count allocations (tests/common/rt_counters.h),
  # which TSan's runtime interposes too; under TSan the alloc test's own
  # self-check (TickAlloc.CounterSeesAllocations) failed. They run in the
  # normal stage, which counts malloc and locks as well.
  TSAN_OPTIONS="suppressions=$SUPP/tsan.supp:halt_on_error=0:second_deadlock_stack=1:history_size=4" \
    ctest --test-dir build-tsan --output-on-failure -j "$JOBS" --timeout 600 -L "^(${TSAN_AREAS// /|})\$" \
      -E '^host_tick_(alloc|rules)_test[.]'
  echo "sanitize: tsan tests took $((SECONDS - t0)) s"
}

case "$WHAT" in
  asan) build_asan; test_asan ;;
  tsan) build_tsan; test_tsan ;;
  all) build_asan; test_asan; build_tsan; test_tsan ;;
  asan-build) build_asan ;;
  asan-test) test_asan ;;
  tsan-build) build_tsan ;;
  tsan-test) test_tsan ;;
esac
