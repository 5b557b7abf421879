#!/usr/bin/env bash
# The runs behind TestBed/results/2026-12-18-peers/README.md (branch accuracy after the merge of
# main, engine defaults unless a run says otherwise). CPU back end on the shared 2-core machine,
# which other builds and tests loaded to 10-15 runnable threads: the seconds are wall times under
# that load, not benchmarks. B = build/Tools, S = ../shared/data, R = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-../shared/data} R=${R:-/tmp/acc-runs}
# Cases from folders: two phantom seeds and two real planning CTs as the anatomy.
$B/disc-simulate/disc-simulate --out $R/phantom-seed1 --seed 1 --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/phantom-seed2 --seed 2 --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/pelvic-seed3 --seed 3 --ct $S/pelvic-ref-002 --flexion 0 --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/pancreas-seed4 --seed 4 --ct $S/pancreas-ct-cbct-001/planning-ct --flexion 0 \
  --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/small-pelvic-seed3 --size small --seed 3 --ct $S/pelvic-ref-002 --flexion 0 \
  --no-dicom --threads 2 --quiet
$B/disc-simulate/disc-simulate --out $R/small-pancreas-seed4 --size small --seed 4 \
  --ct $S/pancreas-ct-cbct-001/planning-ct --flexion 0 --no-dicom --threads 2 --quiet

# E: unit-test-size physics phantoms, four seeds, every peer, truth = identity.
$B/disc-report/disc-report --out $R/E-small-defaults --size small --seeds 1,2,3,4 --identity on --threads 2
# G: unit-test-size cases with a real planning CT as the anatomy, every peer, truth = identity.
$B/disc-report/disc-report --out $R/G-small-realct --size small --case $R/small-pelvic-seed3 \
  --case $R/small-pancreas-seed4 --identity on --threads 2
# B, not finished in the session: the paper-size phantom (seed 1), DISC, demons, truth = identity.
# $B/disc-report/disc-report --out $R/B-identity-defaults --case $R/phantom-seed1 --peers none --identity on --threads 2
# R: the real pancreas pair (CBCT averaged over 2 x 2 in-plane blocks), DISC and demons.
$B/disc-report/disc-report --out $R/R-real --seeds none --real $S/pancreas-ct-cbct-001 --real-shrink 2 --peers none \
  --threads 2
# F: candidate CtBlurSigma = 2 mm (the small CBCT's FDK blur is of its 3.6 mm voxels) on two of the cases above.
$B/disc-report/disc-report --out $R/F-small-ctblur2 --size small --seeds 1 --case $R/small-pelvic-seed3 --peers none \
  --identity off --ct-blur 2.0 --threads 2
# Not finished in the session (see README.md): the paper-size four-case report with every peer.
# $B/disc-report/disc-report --out $R/A-defaults --case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 \
#   --case $R/pancreas-seed4 --identity on --threads 2
# The tables of README.md.
/usr/bin/python3 Resources/Scripts/report-summary.py "small phantoms=$R/E-small-defaults" \
  "small, real CT anatomy=$R/G-small-realct" "CtBlurSigma 2 mm=$R/F-small-ctblur2" "real pair=$R/R-real"
