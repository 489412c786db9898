#!/usr/bin/env bash
# Builds the host SIL, flies scenario 2 (flight params, rotor actuators, 1 kHz / 250 Hz) and
# plots it. Extra arguments go to sim_host (e.g. --params paper --actuators ideal).
# Output: out/scenario2/{timeseries.csv,summary.json,plots/*.png}
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host >/dev/null
cmake --build --preset host --target sim_host
out=out/scenario2
build/host/bin/sim_host --scenario 2 --params flight --actuators rotors --out "${out}" "$@"
/usr/bin/python3 tools/plot_run.py "${out}"
echo "results: ${out}/summary.json  plots: ${out}/plots/"
