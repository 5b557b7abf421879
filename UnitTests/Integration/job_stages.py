#!/usr/bin/env python3
"""One registration job on one Orthanc with PostgreSQL (as multinode_checks.py starts them), for the
README's "Capacity on paper": prints the job's seconds per stage and the index and storage work it
caused (changes in Orthanc's log, instances and bytes written, bytes of the inputs).

Usage: job_stages.py BUILD_DIR CASE_DICOM_DIR   (CASE_DICOM_DIR: ct/, rtstruct/, cbct/, e.g. the
       dicom/ folder of `disc-simulate --out DIR --model analytic`)
Default parameters on the CPU; ports from DISC_TEST_HTTP_PORT (+10, PostgreSQL +20) as the tests.
"""

import glob
import json
import os
import signal
import sys
import tempfile

import multinode_checks
import run_integration as api


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    build, case = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    work = tempfile.mkdtemp(prefix="disc-job-stages-")
    pg = multinode_checks.PostgreSQL(work, api.HTTP_PORT + 20)
    pg.start()
    node = multinode_checks.Node(api, work, os.path.join(build, "Plugin", "libOrthancDISC.so"), 0, pg.port)
    with open(node.config) as f:
        config = json.load(f)
    config["DISC"] = {"NodeId": "job-stages", "Device": "cpu", "AutomaticProcessing": False}
    with open(node.config, "w") as f:
        json.dump(config, f)
    node.start()
    try:
        ct = node.upload(sorted(glob.glob(os.path.join(case, "ct", "*"))))
        node.upload(sorted(glob.glob(os.path.join(case, "rtstruct", "*"))))
        cbct = node.upload(sorted(glob.glob(os.path.join(case, "cbct", "*"))))
        changes, stored = node.get("/changes?last")["Last"], node.get("/statistics")
        _, answer = node.request("POST", "/disc/register", {"CT": ct, "CBCT": cbct, "Force": True})
        job = api.wait_for(lambda: (lambda j: j if j["State"] in ("Success", "Failure") else None)(
            node.get("/jobs/" + answer["ID"])), 1800, "the job")
        after = node.get("/statistics")
        print(json.dumps({"State": job["State"], "Error": job["Content"].get("Error"), "Seconds": job["Content"].get("Seconds"),
                          "Stages": job["Content"].get("Stages"),
                          "Changes": node.get("/changes?last")["Last"] - changes,
                          "InstancesWritten": after["CountInstances"] - stored["CountInstances"],
                          "BytesWritten": int(after["TotalDiskSize"]) - int(stored["TotalDiskSize"]),
                          "InputBytes": int(stored["TotalDiskSize"])}, indent=1))
    finally:
        node.kill(signal.SIGTERM)
        pg.stop()
    return 0 if job["State"] == "Success" else 1


if __name__ == "__main__":
    sys.exit(main())
