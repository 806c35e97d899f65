#!/usr/bin/env bash
# Measures the real-time loop on this machine, as docs/realtime.md reports:
# rt-probe and host side by side on CPU 0 (both SCHED_FIFO 80 where
# permitted), a CPU hog on CPU 1, the host flying a live LCM stick published
# at the same rate by `cybercue stick`, all inside a private loopback-only
# network namespace. Writes <out>/{probe,host}-<rate>.json and host-<rate>.err.
# The host's JSON carries, after the required keys, the stick->setpoint latency
# it measures itself: stick_to_setpoint_us (arrival at the host's receiver ->
# the setpoints computed from it published), split into stick_wait_us (arrival
# -> the tick that reads it) and stick_processing_us (that tick's wake ->
# published), the count over the bound of one period + 1 ms, and for
# comparison sender_to_setpoint_us (the sender's utime stamp -> published).
# STICK_RATE_FACTOR (default 1) sets the stick's rate relative to the host's:
# at 1 the two loops lock at one arbitrary phase, so one run sees one wait; at
# e.g. 0.97 the arrival phase sweeps the whole period, which bounds the worst
# case. HOST_ARGS (default "--condition k1-w0.5") are the host's motion
# arguments, e.g. HOST_ARGS="--condition k1-w0.5 --washout config/washout/mpc.yaml".
#   [STICK_RATE_FACTOR=0.97] [HOST_ARGS=...] scripts/rt-measure.sh BUILD_BIN_DIR OUT_DIR [DURATION_S] [RATES...]
set -euo pipefail
BIN=${1:?bin dir}/cybercue
OUT=${2:?out dir}
DUR=${3:-30}
shift 3 || true
RATES=${*:-100 500}
mkdir -p "$OUT"
HERE=$(cd "$(dirname "$0")" && pwd)
FACTOR=${STICK_RATE_FACTOR:-1}
HOST_ARGS=${HOST_ARGS:---condition k1-w0.5}
for R in $RATES; do
  SR=$(awk -v r="$R" -v f="$FACTOR" 'BEGIN { printf "%g", r * f }')
  "$HERE/netns-run.sh" "
    taskset -c 1 sh -c 'while :; do :; done' & HOG=\$!
    $BIN rt-probe --rate $R --duration $DUR --cpu 0 --timing-out $OUT/probe-$R.json > /dev/null 2> $OUT/probe-$R.err & P=\$!
    $BIN host $HOST_ARGS --stick lcm --rate $R --duration $DUR --cpu 0 --no-platform \
        --timing-out $OUT/host-$R.json > /dev/null 2> $OUT/host-$R.err & H=\$!
    sleep 0.5
    $BIN stick --sine-amp 5 --sine-freq 0.5 --rate $SR --duration $((DUR - 1)) 2> /dev/null
    wait \$H; wait \$P; kill \$HOG
  "
  echo "== $R Hz (stick at $SR Hz)"; echo -n "probe: "; cat "$OUT/probe-$R.json"; echo -n "host:  "; cat "$OUT/host-$R.json"
  grep -h "latency" "$OUT/host-$R.err" || true
done
