#!/usr/bin/env bash
# On a GPU machine without Debian's ITK/DCMTK/Orthanc packages (the team's device machine), in
# about 8 minutes: builds the CUDA back end's CPU-vs-CUDA tests and disc-bench, runs the tests,
# the benchmark, the same benchmark of a baseline source tree when there is one (built the same
# way, run in the same call, so the two compare on one card), and compute-sanitizer's memcheck
# and racecheck on a short subset of the tests when compute-sanitizer is there.
#
#   run-gpu-checks.sh [OUT] [disc-bench arguments...]
#
# SKIP_BASELINE=1 / SKIP_SANITIZER=1 leave those parts out.
# OUT (default: $OUT, else ./gpu-checks) receives seven files (the device tool returns at most
# eight): summary.txt (the device, the steps' times and results, the figures issue #15 asks
# for), tests.log, bench.log/.json, baseline-bench.log/.json and sanitizer.log; the build logs
# stay beside the build folders (their errors go into summary.txt). The baseline is
# $BASELINE_SRC, else ./gpu-baseline under the repository root, else the commit $BASELINE
# (default 92cddcb) when git history is at hand; make one with
#   git archive 92cddcb --prefix=gpu-baseline/ | tar -x
# in the repository root (an untracked folder travels with the working tree).
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-${OUT:-$PWD/gpu-checks}}"
shift || true
build="${BUILD_DIR:-/tmp/disc-gpu-build}"
baseline_build="${BASELINE_BUILD_DIR:-/tmp/disc-gpu-baseline-build}"
jobs="$(nproc)"
mkdir -p "$out"
cuda_args=()
if ! command -v nvcc > /dev/null 2>&1 && [ -x /usr/local/cuda/bin/nvcc ]; then
  cuda_args+=(-DCMAKE_CUDA_COMPILER=/usr/local/cuda/bin/nvcc)
fi
start=$SECONDS
stamp() { echo "[$((SECONDS - start)) s] $*" | tee -a "$out/summary.txt"; }

configure_and_build() {  # source build log targets...
  local src="$1" dir="$2" log="$3"
  shift 3
  cmake -S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DDISC_WITH_ITK=OFF \
    -DDISC_WITH_PLUGIN=OFF ${cuda_args[@]+"${cuda_args[@]}"} > "$log" 2>&1 &&
    cmake --build "$dir" --target "$@" -j "$jobs" >> "$log" 2>&1
}

nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv > "$out/summary.txt" 2>&1
cat "$out/summary.txt"

# The baseline builds alongside this tree (the builds are done before anything is timed).
baseline_src="${BASELINE_SRC:-$root/gpu-baseline}"
if [ ! -d "$baseline_src" ] && git -C "$root" cat-file -e "${BASELINE:-92cddcb}^{commit}" 2>/dev/null; then
  baseline_src=/tmp/disc-gpu-baseline-src
  rm -rf "$baseline_src" && mkdir -p "$baseline_src"
  git -C "$root" archive "${BASELINE:-92cddcb}" | tar -x -C "$baseline_src"
fi
baseline_pid=""
if [ "${SKIP_BASELINE:-0}" = 0 ] && [ -d "$baseline_src" ]; then
  stamp "building the baseline $baseline_src (in the background)"
  configure_and_build "$baseline_src" "$baseline_build" /tmp/disc-gpu-baseline-build.log disc-bench &
  baseline_pid=$!
else
  echo "no baseline (SKIP_BASELINE=1, or no BASELINE_SRC / ./gpu-baseline)" | tee -a "$out/summary.txt"
fi

stamp "building $root"
if ! configure_and_build "$root" "$build" /tmp/disc-gpu-build.log disc-cuda-tests disc-bench; then
  { echo "build failed:"; grep -B2 -A5 -E "error|Error" /tmp/disc-gpu-build.log | head -60; } |
    tee -a "$out/summary.txt"
  exit 1
fi

stamp "disc-cuda-tests"
timeout 200 "$build/UnitTests/Cuda/disc-cuda-tests" 2>&1 |
  tee "$out/tests.log" | grep -vE "^\[ +(RUN|OK) "
tests=${PIPESTATUS[0]}
grep -E "^\[  (PASSED|FAILED) " "$out/tests.log" | tee -a "$out/summary.txt"

baseline_built=0
if [ -n "$baseline_pid" ]; then
  if wait "$baseline_pid"; then
    baseline_built=1
  else
    { echo "baseline build failed:"; tail -30 /tmp/disc-gpu-baseline-build.log; } |
      tee -a "$out/summary.txt"
  fi
fi

# Both benchmarks back to back, nothing else running.
stamp "disc-bench $*"
timeout 150 "$build/Tools/disc-bench/disc-bench" --json "$out/bench.json" "$@" > "$out/bench.log" 2>&1
echo "disc-bench exit status $?" | tee -a "$out/summary.txt"
if [ "$baseline_built" = 1 ]; then
  stamp "baseline disc-bench (no CPU DISC) $*"
  timeout 120 "$baseline_build/Tools/disc-bench/disc-bench" --cpu-max-voxels 0 \
    --json "$out/baseline-bench.json" "$@" > "$out/baseline-bench.log" 2>&1
  echo "baseline disc-bench exit status $?" | tee -a "$out/summary.txt"
fi

sanitizer="$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null)"
if [ "${SKIP_SANITIZER:-0}" = 0 ] && [ -n "$sanitizer" ]; then
  short="CpuVsCuda.EveryStepOfAnIterationAgrees:CpuVsCuda.NonDefaultPatchAndFillRadiiAgree"
  short="$short:CpuVsCuda.FillOverManyPassesAndUnreachableVoxelsAgrees"
  short="$short:CpuVsCuda.AStopInsideABatchKeepsTheLastFieldWithoutSmoothing"
  short="$short:CpuVsCuda.GraphsChangeNothing"
  : > "$out/sanitizer.log"
  for tool in memcheck racecheck; do
    stamp "compute-sanitizer --tool $tool"
    echo "===== compute-sanitizer --tool $tool" >> "$out/sanitizer.log"
    timeout 90 "$sanitizer" --tool "$tool" --error-exitcode 3 \
      "$build/UnitTests/Cuda/disc-cuda-tests" --gtest_filter="$short" > /tmp/disc-gpu-$tool.log 2>&1
    echo "$tool exit status $? (0 clean, 3 errors found, 124 timed out)" | tee -a "$out/summary.txt"
    grep -E "ERROR SUMMARY|RACECHECK SUMMARY|Hazard|Error:|^\[  (PASSED|FAILED) " /tmp/disc-gpu-$tool.log |
      sort | uniq -c | head -10 | tee -a "$out/summary.txt"
    head -c 4000000 /tmp/disc-gpu-$tool.log >> "$out/sanitizer.log"
  done
else
  echo "compute-sanitizer skipped (SKIP_SANITIZER=1 or not on this machine)" | tee -a "$out/summary.txt"
fi

# The figures issue #15 asks for, this tree first, then the baseline.
for log in bench baseline-bench; do
  [ -f "$out/$log.log" ] || continue
  {
    echo "== $log"
    grep -E "^case|CUDA DISC|CUDA plain demons|CPU DISC |before the levels|level [0-9] \(|DISC iteration at full|fill \(all passes\)|CPU vs CUDA|SetInputs|ValidMeans|MedianPatchRatio|BeginLevel|WarpMoving|Download|one image" "$out/$log.log"
  } >> "$out/summary.txt"
done
stamp "done"
cat "$out/summary.txt"
exit "$tests"
