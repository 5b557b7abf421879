#!/usr/bin/env bash
# Packs disc-register and disc-simulate as built here (Debian 12, with ITK, DCMTK and CUDA), the
# Debian libraries they load that an Ubuntu GPU machine lacks, and the real pancreas CT/CBCT pair
# into one archive that run-gpu-end-to-end.sh unpacks on the team's device machine (which has no
# Debian packages). glibc, libstdc++ and the CUDA runtime are the device's own (newer) ones.
#
#   make-device-bundle.sh BUILD_DIR DATA_DIR ARCHIVE
#   e.g. make-device-bundle.sh build ../shared/data/pancreas-ct-cbct-001 .e2e/e2e-bundle.tar.xz
# (put the archive in a folder .git/info/exclude ignores and name that folder in the run's carry).
set -euo pipefail
build="$1" data="$2" archive="$3"
stage="$(mktemp -d)"
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage/lib" "$stage/data"
tools=("$build/Tools/disc-register/disc-register" "$build/Tools/disc-simulate/disc-simulate")
cp "${tools[@]}" "$stage/"
ldd "${tools[@]}" | awk '$3 ~ /^\// {print $3}' | sort -u |
  grep -vE '/(libc|libm|libdl|libpthread|librt|libstdc\+\+|libgcc_s|libcudart)\.so' |
  while read -r lib; do cp -L "$lib" "$stage/lib/"; done
# DCMTK reads its data dictionary from the path it was built with (Debian's libdcmtk folder).
mkdir -p "$stage/share"
cp /usr/share/libdcmtk*/dicom.dic /usr/share/libdcmtk*/private.dic "$stage/share/"
cp -r "$data/planning-ct" "$data/cbct-cb07" "$data/rtstruct-planning-ct" "$stage/data/"
mkdir -p "$(dirname "$archive")"
tar -C "$stage" -cf - . | xz -T0 -6 > "$archive"
ls -la "$archive"
