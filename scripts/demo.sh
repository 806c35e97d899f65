#!/usr/bin/env bash
# Installs the dependencies, builds cybercue and runs the main job:
#  1. the seed's four motion conditions flown by the simulated pilot, with a
#     table of RMS e, RMS u, crossover and the Schroeder point per condition
#     (runs in out/demo/);
#  2. the seed's experiment with six simulated subjects (4 conditions x 6
#     subjects x 5 repetitions, identified and compared as in Fig. 7), with its
#     report in out/seed-roll/report.md;
#  3. a headless dry run of the experiment session (config/protocols/seed-roll.yaml)
#     for one subject flown by the simulated pilot instead of a person at the
#     pilot station (cybercue cockpit): Latin-square order, training to the
#     asymptote, measurement runs, manifest (data in out/session/S1/).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCYBERCUE_UNITY_BUILD=ON  # a clean build: unity batches (CMakeLists.txt)
cmake --build build -j "$(nproc)" --target cybercue  # only what the demo runs
./build/bin/cybercue demo --out-dir out/demo
echo
./build/bin/cybercue experiment --plan config/experiments/seed-roll.yaml --out out/seed-roll --force
echo
# --fast-clock (no sleeping between ticks) is for dry runs only and refused with a
# platform attached; memq:// keeps the messages in this process.
rm -rf out/session
./build/bin/cybercue session --protocol config/protocols/seed-roll.yaml --subject S1 --data out/session \
  --pilot config/pilots/motion.yaml --no-platform --fast-clock --lcm-url memq:// 2>&1 | tail -n 3
echo
echo "Experiment report: out/seed-roll/report.md (figures in out/seed-roll/figures/)"
echo "Session dry run: out/session/S1/session.json (a person flies it with cybercue cockpit: docs/human-in-the-loop.md)"
