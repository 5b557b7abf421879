#!/usr/bin/env bash
# On a GPU machine without Debian's ITK/DCMTK/Orthanc packages (the team's device machine):
# builds the engine, the CUDA back end, its CPU-vs-CUDA tests and disc-bench, runs the tests,
# then the benchmark. Logs and bench.json go to $1 (default: ./gpu-checks); extra arguments go to
# disc-bench (e.g. --sizes 256x256x68 --repeat 1).
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$PWD/gpu-checks}"
shift || true
build="${BUILD_DIR:-/tmp/disc-gpu-build}"
mkdir -p "$out"

nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv | tee "$out/device.txt"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDISC_WITH_ITK=OFF \
  -DDISC_WITH_PLUGIN=OFF > "$out/configure.log" 2>&1 || { tail -20 "$out/configure.log"; exit 1; }
cmake --build "$build" --target disc-cuda-tests disc-bench -j "$(nproc)" > "$out/build.log" 2>&1 ||
  { grep -B2 -A5 error "$out/build.log" | head -60; exit 1; }
"$build/UnitTests/Cuda/disc-cuda-tests" 2>&1 | tee "$out/tests.log" | grep -vE "^\[ +(RUN|OK) "
tests=${PIPESTATUS[0]}
"$build/Tools/disc-bench/disc-bench" --json "$out/bench.json" "$@" 2>&1 | tee "$out/bench.log"
exit "$tests"
