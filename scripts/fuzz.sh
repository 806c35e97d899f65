#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/hardening.md) with clang in
# build-fuzz and runs each one for SECONDS, starting from the committed seed
# corpus fuzz/corpus/<loader>/ and the regression inputs fuzz/regressions/<loader>/
# (copied to a scratch dir, so runs never grow the committed corpus).
# Runs every target, then fails if any found a crash, a hang (> 5 s on one
# input), an out-of-memory (> 2048 MB), a sanitizer report or an escape other
# than a one-line InputError; the reproducer is left in build-fuzz/findings/<loader>/.
#   scripts/fuzz.sh [SECONDS]            (default 10)
#   FUZZ_TARGETS="pilot plan" scripts/fuzz.sh 60   (a subset)
#   FUZZ_JOBS=2 scripts/fuzz.sh 600      (targets run two at a time)
#   FUZZ_BUILD_ONLY=1 scripts/fuzz.sh    (configure and build only)
#   FUZZ_CPU=1 scripts/fuzz.sh 600       (SECONDS of CPU time per target, not
#                                         wall: for long runs on a shared machine,
#                                         e.g. under `nice -n 19`; a hang is then
#                                         one input over FUZZ_TIMEOUT s of wall
#                                         time, default 120, instead of 5)
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
SECONDS_EACH=${1:-10}
B=$REPO/build-fuzz
CXX=${FUZZ_CXX:-clang++-16}
CC=${FUZZ_CC:-clang-16}
JOBS=${FUZZ_JOBS:-1}
CPU_BUDGET=${FUZZ_CPU:-0}

command -v "$CXX" >/dev/null || { echo "fuzz: $CXX not found (apt-get install clang-16 libclang-rt-16-dev)" >&2; exit 1; }

t0=$SECONDS
cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCYBERCUE_FUZZ=ON -DBUILD_TESTING=OFF -DCYBERCUE_BUILD_BENCH=OFF -DCYBERCUE_BUILD_PYTHON=OFF >/dev/null
cmake --build "$B" -j "$(nproc)" --target cybercue_fuzzers
echo "fuzz: built in $((SECONDS - t0)) s"
if [ "${FUZZ_BUILD_ONLY:-0}" = 1 ]; then exit 0; fi  # .ci/run builds ahead, runs later

targets=()
if [ -n "${FUZZ_TARGETS:-}" ]; then
  read -r -a targets <<<"$FUZZ_TARGETS"
else
  for d in fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi

# Readable stacks in the logs when an llvm-symbolizer is installed (Debian: llvm).
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ]; then
  for s in llvm-symbolizer-16 /usr/lib/llvm-16/bin/llvm-symbolizer llvm-symbolizer; do
    if p=$(command -v "$s"); then export ASAN_SYMBOLIZER_PATH=$p; break; fi
  done
fi
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$REPO/scripts/sanitizers/lsan.supp:print_suppressions=0"
mkdir -p "$B/findings" "$B/logs"

run_one() {  # loader
  local name=$1 exe=$B/fuzz/${1}_fuzz
  [ -x "$exe" ] || { echo "fuzz: no target $exe" >&2; return 1; }
  local work=$B/corpus-run/$name out=$B/findings/$name
  rm -rf "$work" && mkdir -p "$work" "$out"
  cp fuzz/corpus/"$name"/* "$work"/
  if [ -d fuzz/regressions/"$name" ]; then cp fuzz/regressions/"$name"/* "$work"/; fi
  local log=$B/logs/$name.log
  # bash's time keyword: wall and CPU seconds of the target (the CPU time is
  # what a run got on a shared machine; -max_total_time counts wall time).
  local TIMEFORMAT='%R %U %S' rc=0
  if [ "$CPU_BUDGET" = 1 ]; then
    # A CPU-time budget: no wall limit; a watchdog reads the target's CPU time
    # (libFuzzer's -timeout is wall time: a fuzzer starved by other work on a
    # shared machine took 7 s for a 15 ms input, hence the longer timeout)
    # (/proc/PID/stat utime + stime) every second and, once it has had SECONDS
    # of CPU, asks it to stop with SIGUSR1: libFuzzer's graceful exit, which
    # ends the loop after the current input, prints the final stats and exits
    # 0. Not SIGINT: libFuzzer's SIGINT handler allocates, and once it landed
    # while the target was inside the allocator and deadlocked (stick_profile,
    # after 600 CPU-s and 812 422 clean inputs; gdb: InterruptCallback ->
    # DirPlusFile -> operator new waiting on the allocator's lock).
    { time {
        "$exe" "$work" -max_total_time=0 -timeout="${FUZZ_TIMEOUT:-120}" -rss_limit_mb=2048 \
          -artifact_prefix="$out/" -print_final_stats=1 >"$log" 2>&1 &
        local pid=$! tck cpu
        tck=$(getconf CLK_TCK)
        while kill -0 "$pid" 2>/dev/null; do
          sleep 1
          cpu=$(awk '{print int(($14 + $15) / '"$tck"')}' /proc/"$pid"/stat 2>/dev/null || echo 0)
          if [ "$cpu" -ge "$SECONDS_EACH" ]; then kill -USR1 "$pid" 2>/dev/null || true; break; fi
        done
        wait "$pid" || rc=$?
        return_rc() { return "$rc"; }
        return_rc
      }; } 2>"$B/logs/$name.time" || rc=$?
  else
    { time "$exe" "$work" -max_total_time="$SECONDS_EACH" -timeout=5 -rss_limit_mb=2048 \
        -artifact_prefix="$out/" -print_final_stats=1 >"$log" 2>&1; } 2>"$B/logs/$name.time" || rc=$?
  fi
  if [ $rc -eq 0 ]; then
    local wall user sys
    read -r wall user sys <"$B/logs/$name.time"
    echo "fuzz: $name ok ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') inputs in ${wall} s wall, $(awk -v u="$user" -v s="$sys" 'BEGIN{printf "%.1f", u+s}') s CPU, corpus $(ls "$work" | wc -l))"
  else
    echo "fuzz: $name FAILED; log $log, reproducer in $out/:" >&2
    grep -E "ERROR|SUMMARY|uncaught|fuzz:|Test unit written" "$log" | head -20 >&2
    return 1
  fi
}

status=0
if [ "$JOBS" -le 1 ]; then
  for n in "${targets[@]}"; do run_one "$n" || status=1; done
else
  pids=()
  for n in "${targets[@]}"; do
    run_one "$n" & pids+=($!)
    if [ ${#pids[@]} -ge "$JOBS" ]; then wait "${pids[0]}" || status=1; pids=("${pids[@]:1}"); fi
  done
  for p in "${pids[@]}"; do wait "$p" || status=1; done
fi
echo "fuzz: ${#targets[@]} targets x ${SECONDS_EACH} s, total $((SECONDS - t0)) s"
exit $status
