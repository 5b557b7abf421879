#!/usr/bin/env bash
# Installs the Debian 12 packages DISC-Orthanc needs to build, test and run (as root, or with
# sudo). Skips apt entirely when everything is already there.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libinsighttoolkit5-dev libgdcm-tools
  libfftw3-dev  # ITK's FFT module links it; the ITK package only recommends it
  libdcmtk-dev dcmtk
  orthanc orthanc-dev orthanc-webviewer
  orthanc-postgresql postgresql  # several nodes on one index (UnitTests/Integration/multinode_checks.py)
  libjsoncpp-dev zlib1g-dev
  libgtest-dev
  dicom3tools
  elastix plastimatch  # disc-report's peers (TestBed/peers/)
  python3 curl
  python3-pydicom python3-numpy  # the integration test's independent REG reader
  chromium  # the review station's end-to-end check (headless, driven over DevTools)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
# Orthanc's package starts a system service; the tests and the demo run their own instances.
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
if command -v systemctl >/dev/null 2>&1 && systemctl is-active --quiet orthanc 2>/dev/null; then
  $sudo systemctl stop orthanc || true
fi
