#!/usr/bin/python3
"""Writes a copy of a DICOM series with new Series and SOP Instance UIDs (a new CBCT of the same
patient and study), for the fault-injection checks. Debian's python3 (pydicom).

Usage: clone_series.py SOURCE_DIR TARGET_DIR SERIES_NUMBER DESCRIPTION [MANUFACTURER]
MANUFACTURER, when given, also replaces the Station Name (a scanner no CBCT rule knows).
"""
import os
import sys

import pydicom
from pydicom.uid import generate_uid


def main():
    source, target, number, description = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    manufacturer = sys.argv[5] if len(sys.argv) > 5 else None
    os.makedirs(target, exist_ok=True)
    series_uid = generate_uid()
    for name in sorted(os.listdir(source)):
        dataset = pydicom.dcmread(os.path.join(source, name))
        dataset.SeriesInstanceUID = series_uid
        dataset.SOPInstanceUID = generate_uid()
        dataset.file_meta.MediaStorageSOPInstanceUID = dataset.SOPInstanceUID
        dataset.SeriesNumber = number
        dataset.SeriesDescription = description
        if manufacturer is not None:
            dataset.Manufacturer = manufacturer
            dataset.StationName = manufacturer
        dataset.save_as(os.path.join(target, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
