#!/bin/bash
# Integration test of the Orthanc plugin: starts Debian's Orthanc on 127.0.0.1:18042 (DICOM
# 14242) with the plugin of BUILD_DIR and a temporary storage, sends a synthetic study by REST
# and by C-STORE, and checks the jobs, outputs and errors (UnitTests/Integration).
# Usage: Resources/Scripts/run-integration.sh BUILD_DIR
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
cmake --build "$build" --target OrthancDISC disc-integration-case disc-output-metrics -j2 >/dev/null
exec python3 "$root/UnitTests/Integration/run_integration.py" "$build"
