#!/usr/bin/env bash
# The runs behind TestBed/results/2026-12-18-stopping/README.md (main a8a1d9f..5cb98cf): CPU back
# end, 2 threads, on the 2-core machine; the report's seconds are wall times with other runs of
# this list beside them at times, not benchmarks. B = build/Tools, S = the shared data folder,
# R = the case folders (made by 2026-12-18-fov-margin/commands.sh, plus phantom seed 2 below),
# C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/cap}
$B/disc-simulate/disc-simulate --out $R/phantom-seed2 --seed 2 --no-dicom --threads 2 --quiet

# 1. Why: the cap per level against the field error (disc-register on the case folders, scored
#    by disc-eval; a cap applies to both levels), and the relative rule at 0.1 and 0.2.
for c in phantom-seed1 pelvic-seed3 pancreas-seed4; do
  for n in 10 20 30 60 120 300; do
    $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/$c-n$n --device cpu --quiet \
      --max-iterations $n --stop-relative 0
  done
  for r in 0.1 0.2; do
    $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/$c-r$r --device cpu --quiet \
      --stop-relative $r
  done
  $B/disc-eval/disc-eval --case $R/$c --threads 2 $(for x in $C/$c-n* $C/$c-r*; do echo --disc $x; done)
done

# The engine benchmark's phantom through the pipeline (analytic CBCT, the CT on the CBCT grid).
$B/disc-simulate/disc-simulate --out $C/sc1 --model analytic --ct-on-cbct-grid --no-dicom --quiet --threads 2
for r in 0 0.2; do
  $B/disc-register/disc-register --ct $C/sc1/ct.mha --cbct $C/sc1/cbct.mha --out $C/sc1-r$r --device cpu --quiet \
    --no-rigid --stop-relative $r
done
$B/disc-eval/disc-eval --case $C/sc1 --disc $C/sc1-r0 --disc $C/sc1-r0.2 --threads 2

# 2. The paper-size report with every peer and the identity runs (paper-after/), and the same
#    cases with the published rule alone, DISC and demons (paper-before/).
cases="--case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 --case $R/pancreas-seed4"
$B/disc-report/disc-report --out $C/paper-after $cases --identity on --threads 2
$B/disc-report/disc-report --out $C/paper-before $cases --identity on --threads 2 --peers none --stop-relative 0

# 3. The small cases with the identity runs (copied as small-before/ for 0 and small-after/ for 0.2).
for r in 0 0.2; do
  $B/disc-report/disc-report --out $C/small-r$r --size small --seeds 1,2 --case $R/small-pelvic-seed3 \
    --case $R/small-pancreas-seed4 --peers none --identity on --threads 2 --stop-relative $r
done

# 4. The real pancreas pair (CB07, the expert's CBCT contours), both rules, with and without the
#    rigid stage.
for rigid in "" --no-rigid; do
  $B/disc-report/disc-report --out $C/real${rigid:+-norigid}-after --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 $rigid
  $B/disc-report/disc-report --out $C/real${rigid:+-norigid}-before --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
    --stop-relative 0 $rigid
done

# 5. Speed on the idle machine, and DISC beside elastix in one report.
$B/disc-bench/disc-bench --sizes 256x256x68 --no-cuda --threads 2 --repeat 1
$B/disc-bench/disc-bench --sizes 512x512x136 --no-cuda --threads 2 --repeat 1 --cpu-max-voxels 40000000
$B/disc-report/disc-report --out $C/elastix-timing --case $R/phantom-seed1 --case $R/phantom-seed2 --peers elastix \
  --identity off --threads 2

# 6. A window of 5 (README's last section), disc-register + disc-eval on the paper-size cases.
for c in phantom-seed1 phantom-seed2 pelvic-seed3 pancreas-seed4; do
  for cfg in "5 0.1" "5 0.2" "10 0.2"; do
    set -- $cfg
    $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/$c-w$1r$2 --device cpu --quiet \
      --stop-window $1 --stop-relative $2
  done
  $B/disc-eval/disc-eval --case $R/$c --threads 2 --disc $C/$c-w10r0.2 --disc $C/$c-w5r0.2 --disc $C/$c-w5r0.1
done
