#!/usr/bin/env bash
# Builds and runs the whole test suite twice: the host preset, then ASan + UBSan (debug-asan).
set -euo pipefail
cd "$(dirname "$0")/.."
for preset in host debug-asan; do
  echo "=== preset ${preset} ==="
  cmake --preset "${preset}"
  cmake --build --preset "${preset}"
  ctest --preset "${preset}"
done
