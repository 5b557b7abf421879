#!/usr/bin/python3
"""Writes a copy of a DICOM series as another patient's (PatientID and PatientName replaced; the
UIDs kept, so an RTSTRUCT copied alike still references its CT; Orthanc's identifiers hash the
PatientID too, so the copy is a resource of its own), or with SERIES_NUMBER and DESCRIPTION a new
series of that patient (new Series and SOP Instance UIDs), for the multi-node checks. Debian's
python3 (pydicom).

Usage: clone_patient.py SOURCE_DIR TARGET_DIR PATIENT_ID [SERIES_NUMBER DESCRIPTION]
"""
import os
import sys

import pydicom
from pydicom.uid import generate_uid


def main():
    source, target, patient = sys.argv[1], sys.argv[2], sys.argv[3]
    new_series = len(sys.argv) > 5
    os.makedirs(target, exist_ok=True)
    series_uid = generate_uid()
    for name in sorted(os.listdir(source)):
        dataset = pydicom.dcmread(os.path.join(source, name))
        dataset.PatientID = patient
        dataset.PatientName = "MULTINODE^" + patient
        if new_series:
            dataset.SeriesInstanceUID = series_uid
            dataset.SOPInstanceUID = generate_uid()
            dataset.file_meta.MediaStorageSOPInstanceUID = dataset.SOPInstanceUID
            dataset.SeriesNumber = int(sys.argv[4])
            dataset.SeriesDescription = sys.argv[5]
        dataset.save_as(os.path.join(target, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
