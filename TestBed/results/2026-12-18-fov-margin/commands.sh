#!/usr/bin/env bash
# The runs behind TestBed/results/2026-12-18-fov-margin/README.md (branch accuracy2, main 94e45ac
# plus FovMargin). CPU back end on the shared 2-core machine (load 5-29 runnable threads from other
# engineers' builds and tests): the seconds are wall times under that load, not benchmarks.
# B = build/Tools, S = the shared data folder, R = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2}
# The cases (the same commands as 2026-12-18-peers/commands.sh: its set-up, rigid and elastix rows
# come out identical, so the cases are the same).
$B/disc-simulate/disc-simulate --out $R/phantom-seed1 --seed 1 --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/pelvic-seed3 --seed 3 --ct $S/pelvic-ref-002 --flexion 0 --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/small-pelvic-seed3 --size small --seed 3 --ct $S/pelvic-ref-002 --flexion 0 \
  --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/small-pancreas-seed4 --size small --seed 4 \
  --ct $S/pancreas-ct-cbct-001/planning-ct --flexion 0 --no-dicom --threads 2 --quiet
# First version (commits 3a96177..18f2296: the deformable stage cropped to the force region's box).
# Paper size, every peer, FovMargin 20 mm (paper-size/). Before: 2026-12-18-peers/paper-size (the
# same command without --fov-margin, FovMargin did not exist: the force reached the edge).
$B/disc-report/disc-report --out $R/P-paper-fovmargin20 --case $R/phantom-seed1 --case $R/pelvic-seed3 --identity off \
  --threads 2 --fov-margin 20
# Paper size, FovMargin 10 mm, DISC and demons only (paper-size-m10/, if it finished: see README.md).
$B/disc-report/disc-report --out $R/P-paper-fovmargin10 --case $R/phantom-seed1 --case $R/pelvic-seed3 --peers none \
  --identity off --threads 2 --fov-margin 10
# Small (64x64x24) cases, DISC and demons, truth = identity, FovMargin 0 / 10 / 20 mm (small-m0/10/20).
for m in 0 10 20; do
  $B/disc-report/disc-report --out $R/S-small-m$m --size small --seeds 1,2 --case $R/small-pelvic-seed3 \
    --case $R/small-pancreas-seed4 --peers none --identity on --threads 2 --fov-margin $m
done
# The committed version (the valid region's box; commit dad8503): paper size FovMargin 10, and the
# small cases with FovMargin 10 and 20 (paper-size-m10-fullbox/, small-m10-fullbox/, small-m20-fullbox/).
$B/disc-report/disc-report --out $R/P2-paper-fovmargin10 --case $R/phantom-seed1 --case $R/pelvic-seed3 --peers none \
  --identity off --threads 2 --fov-margin 10
for m in 10 20; do
  $B/disc-report/disc-report --out $R/S2-small-m$m --size small --seeds 1,2 --case $R/small-pelvic-seed3 \
    --case $R/small-pancreas-seed4 --peers none --identity on --threads 2 --fov-margin $m
done
# After the default change: the pancreas-anatomy paper-size case, every peer, defaults
# (paper-pancreas-default/), and the same with FovMargin 0, DISC and demons (paper-pancreas-m0/).
$B/disc-simulate/disc-simulate --out $R/pancreas-seed4 --seed 4 --ct $S/pancreas-ct-cbct-001/planning-ct --flexion 0 \
  --no-dicom --threads 2 --quiet
$B/disc-report/disc-report --out $R/Q-pancreas-m10 --case $R/pancreas-seed4 --identity off --threads 2
$B/disc-report/disc-report --out $R/Q-pancreas-m0 --case $R/pancreas-seed4 --peers none --identity off --threads 2 \
  --fov-margin 0
# The tables of README.md.
/usr/bin/python3 Resources/Scripts/report-summary.py "paper, FovMargin 20=$R/P-paper-fovmargin20" \
  "small, FovMargin 0=$R/S-small-m0" "small, FovMargin 10=$R/S-small-m10" "small, FovMargin 20=$R/S-small-m20" \
  "paper, FovMargin 10, full box=$R/P2-paper-fovmargin10" "small, FovMargin 10, full box=$R/S2-small-m10" \
  "small, FovMargin 20, full box=$R/S2-small-m20"
