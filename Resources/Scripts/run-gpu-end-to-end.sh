#!/usr/bin/env bash
# On the device machine, with the archive make-device-bundle.sh packed: the whole registration
# outside Orthanc, timed stage by stage by disc-register (read, DICOM decode, rigid, resample,
# deformable, propagation, DICOM encode), on
#   - a 256x256x68 CBCT simulated (cone-beam physics) from the real 512x512x79 pancreas planning
#     CT, with the CT's body RTSTRUCT;
#   - the real pancreas pair: 512x512x134 CBCT, 512x512x79 CT and the planning RTSTRUCT;
# each on CUDA twice (the first run pays the CUDA context) and the small case once on the CPU.
#
#   run-gpu-end-to-end.sh ARCHIVE OUT [disc-register options...]
# SIMULATE_ARGS (e.g. "--model analytic", quicker) go to disc-simulate; REPEAT (default 2) is the
# number of CUDA runs of each case; SKIP_CPU=1 leaves the CPU run out.
# OUT receives e2e.txt (the table) and summaries.tar.gz (the summary.json of every run).
set -uo pipefail
archive="$1" out="$2"
shift 2
TIMEFORMAT="%R s wall"
work=/tmp/disc-e2e
rm -rf "$work" && mkdir -p "$work/summaries" "$out"
tar -xJf "$archive" -C "$work" || exit 1
export LD_LIBRARY_PATH="$work/lib:/usr/local/cuda/lib64${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export DCMDICTPATH="$work/share/dicom.dic:$work/share/private.dic"
report="$out/e2e.txt"
{ nvidia-smi --query-gpu=name,driver_version --format=csv,noheader; nproc; } > "$report" 2>&1

start=$SECONDS
"$work/disc-simulate" --out "$work/sim256" --ct "$work/data/planning-ct" --quiet ${SIMULATE_ARGS:-} >> "$report" 2>&1
status=$?
echo "disc-simulate ${SIMULATE_ARGS:-(physics)}, 256x256x68: $((SECONDS - start)) s, exit status $status" >> "$report"

extra=("$@")
run() {  # name device ct cbct rtstruct
  local name="$1" device="$2"
  echo "$name" >> "$report"
  { time "$work/disc-register" --ct "$3" --cbct "$4" --rtstruct "$5" --dicom-out --device "$device" --quiet \
      --out "$work/$name" "${extra[@]}" ; } >> "$report" 2>&1
  echo "  exit status $?" >> "$report"
  [ -f "$work/$name/summary.json" ] || return
  cp "$work/$name/summary.json" "$work/summaries/$name.json"
  python3 - "$work/$name/summary.json" >> "$report" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["deformable"]
stages = ", ".join(f'{x["stage"]} {x["seconds"]:.3f}' for x in s["stages"])
job = sum(x["seconds"] for x in s["stages"] if x["stage"] in
          ("decode", "rigid", "resample", "deformable", "propagation", "encode"))
print(f'  backend {d["backend"]}; iterations {d["iterationsPerLevel"]}; before levels '
      f'{d["secondsBeforeLevels"]:.3f} s, levels {[round(x, 3) for x in d["secondsPerLevel"]]} s')
print(f'  {stages}')
print(f'  decode..encode {job:.3f} s')
PY
}
p="$work/data"
rs="$(ls "$p"/rtstruct-planning-ct/*.dcm | head -1)"
for n in $(seq "${REPEAT:-2}"); do
  run "sim256-cuda-$n" cuda "$work/sim256/dicom/ct" "$work/sim256/dicom/cbct" "$work/sim256/dicom/rtstruct/RS0000.dcm"
  run "pancreas512-cuda-$n" cuda "$p/planning-ct" "$p/cbct-cb07" "$rs"
done
[ "${SKIP_CPU:-0}" = 1 ] || run sim256-cpu cpu "$work/sim256/dicom/ct" "$work/sim256/dicom/cbct" "$work/sim256/dicom/rtstruct/RS0000.dcm"
tar -C "$work" -czf "$out/summaries.tar.gz" summaries
cat "$report"
