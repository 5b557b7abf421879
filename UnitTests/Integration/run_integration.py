#!/usr/bin/env python3
"""Integration test of the DISC plugin against a real Orthanc (Debian's /usr/sbin/Orthanc).

Usage: run_integration.py BUILD_DIR

Starts Orthanc on 127.0.0.1:18042 (DICOM 14242; DISC_TEST_HTTP_PORT / DISC_TEST_DICOM_PORT move
them, a second Orthanc, the DICOM peer the outputs are forwarded to, takes the ports 2 above)
with its own temporary storage, a short StableAge and the built plugin; writes the synthetic
study with disc-integration-case; sends the CT and RTSTRUCT by POST /instances and the CBCT by
C-STORE (storescu) so that the automatic path runs; then checks jobs, outputs (dciodvfy, Dice
against the truth), the REST API's answers and errors, cancellation, and that an unusable series
fails with nothing written; outputs_checks.py checks what the outputs are worth downstream;
fault_checks.py (its own Orthanc, 4 ports above, its peer 5 above) cancels and kills jobs in every
stage and restarts; soak_checks.py (8 ports above) sends 20 CBCTs of 10 patients over two restarts;
auth_checks.py (14 ports above, with authentication) checks that a review decision names its HTTP user.
multinode_checks.py runs 3 nodes on one PostgreSQL index (ports 10 to 12 and 20 above).
Python standard library only; outputs_checks.py runs reg_reader.py with Debian's python3 (pydicom).
"""

import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

import auth_checks
import fault_checks
import inputs_checks
import multinode_checks
import outputs_checks
import processes
import review_checks
import soak_checks

HTTP_PORT = int(os.environ.get("DISC_TEST_HTTP_PORT", "18042"))
DICOM_PORT = int(os.environ.get("DISC_TEST_DICOM_PORT", "14242"))
PEER_HTTP_PORT = HTTP_PORT + 2
PEER_DICOM_PORT = DICOM_PORT + 2
PEER = "DISCPEER"
BASE = "http://127.0.0.1:%d" % HTTP_PORT
DICE_BOUND = 0.75  # propagated structures must overlap the truth at least this much
ORTHANC = "/usr/sbin/Orthanc"

# Small engine settings so that a job takes seconds on 2 cores.
FAST_PARAMETERS = {
    "Levels": 2,
    "MaxIterationsPerLevel": 40,
    "Rigid": {"Levels": 2, "IterationsPerLevel": 60, "SamplingFraction": 0.5},
}

failures = []


def check(condition, what):
    print(("  ok    " if condition else "  FAIL  ") + what, flush=True)
    if not condition:
        failures.append(what)
    return condition


def request(method, path, body=None, base=None, headers=None):
    """(status, parsed JSON or raw bytes) of an HTTP request to Orthanc (`base`: another one)."""
    data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
    req = urllib.request.Request((base or BASE) + path, data=data, method=method, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=300) as answer:
            status, payload = answer.status, answer.read()
    except urllib.error.HTTPError as error:
        status, payload = error.code, error.read()
    try:
        return status, json.loads(payload)
    except ValueError:
        return status, payload


def get(path, base=None):
    status, value = request("GET", path, base=base)
    if status != 200:
        raise RuntimeError("GET %s answered %d: %s" % (path, status, value))
    return value


def wait_for(predicate, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.25)
    raise RuntimeError("timed out waiting for " + what)


def wait_job(job_id, timeout=240):
    def finished():
        job = get("/jobs/" + job_id)
        return job if job["State"] in ("Success", "Failure") else None
    return wait_for(finished, timeout, "job " + job_id)


def disc_jobs():
    return [j for j in get("/jobs?expand") if j["Type"] == "DISC"]


def instance_count():
    return get("/statistics")["CountInstances"]


def dciodvfy_errors(path):
    result = subprocess.run(["dciodvfy", path], capture_output=True, text=True)
    return [line for line in (result.stdout + result.stderr).splitlines() if line.startswith("Error")]


def upload_folder(folder):
    ids = []
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as f:
            status, answer = request("POST", "/instances", f.read())
        if status != 200:
            raise RuntimeError("upload of %s failed: %s" % (name, answer))
        ids.append(answer)
    return ids


def write_configuration(work, plugin):
    config = {
        "Name": "DISC-integration",
        "StorageDirectory": os.path.join(work, "storage"),
        "IndexDirectory": os.path.join(work, "storage"),
        "HttpPort": HTTP_PORT,
        "DicomPort": DICOM_PORT,
        "DicomAet": "DISCTEST",
        "RemoteAccessAllowed": False,
        "AuthenticationEnabled": False,
        "StableAge": 2,
        "ConcurrentJobs": 2,
        "JobsHistorySize": 100,
        "Plugins": [plugin],
        "DicomModalities": {PEER: [PEER, "127.0.0.1", PEER_DICOM_PORT]},
        "DISC": {
            "AutomaticProcessing": True,
            "Device": "cpu",
            "ConcurrentJobs": 1,
            "ForwardTo": PEER,
            "Parameters": FAST_PARAMETERS,
        },
    }
    path = os.path.join(work, "orthanc.json")
    with open(path, "w") as f:
        json.dump(config, f, indent=2)
    return path


def write_peer_configuration(work):
    """A plain Orthanc (no plugin) that receives the forwarded outputs by C-STORE."""
    config = {"Name": PEER, "StorageDirectory": os.path.join(work, "peer-storage"),
              "IndexDirectory": os.path.join(work, "peer-storage"), "HttpPort": PEER_HTTP_PORT,
              "DicomPort": PEER_DICOM_PORT, "DicomAet": PEER, "RemoteAccessAllowed": False,
              "AuthenticationEnabled": False, "Plugins": []}
    path = os.path.join(work, "peer.json")
    with open(path, "w") as f:
        json.dump(config, f, indent=2)
    return path


def require_free_ports(config):
    """Refuses to start where another server (another test run, a developer's Orthanc) holds one of
    the configuration's ports: the checks would otherwise talk to it."""
    with open(config) as f:
        settings = json.load(f)
    for key in ("HttpPort", "DicomPort"):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            if probe.connect_ex(("127.0.0.1", settings[key])) == 0:
                raise RuntimeError("port %d (%s of %s) is already in use; set DISC_TEST_HTTP_PORT / "
                                   "DISC_TEST_DICOM_PORT to free ones" % (settings[key], key, config))


def start_orthanc(config, log_path, base=None):
    require_free_ports(config)
    log = open(log_path, "w")
    process = subprocess.Popen([ORTHANC, "--verbose", config], stdout=log, stderr=subprocess.STDOUT)

    def up():
        if process.poll() is not None:
            raise RuntimeError("Orthanc exited with %d (see %s)" % (process.returncode, log_path))
        try:
            return get("/system", base)
        except (urllib.error.URLError, ConnectionError, RuntimeError):
            return None
    wait_for(up, 60, "Orthanc to start")
    return process


def stop_orthanc(process):
    processes.stop(process)


def test_bad_configuration(work, plugin):
    print("Bad configuration stops Orthanc with a message naming the key")
    path = os.path.join(work, "bad.json")
    with open(path, "w") as f:
        json.dump({"Name": "bad", "StorageDirectory": os.path.join(work, "bad-storage"),
                   "HttpPort": HTTP_PORT + 1, "DicomPort": DICOM_PORT + 1, "Plugins": [plugin],
                   "DISC": {"Parameters": {"Levls": 2}}}, f)
    result = subprocess.run([ORTHANC, path], capture_output=True, text=True, timeout=60)
    output = result.stdout + result.stderr
    check(result.returncode != 0, "Orthanc refuses to run (exit code %d)" % result.returncode)
    check("DISC.Parameters.Levls" in output, "the log names DISC.Parameters.Levls")


def test_automatic(case):
    print("CBCT by C-STORE is registered on arrival")
    upload_folder(os.path.join(case, "ct"))
    upload_folder(os.path.join(case, "rtstruct"))
    cbct_files = [os.path.join(case, "cbct", n) for n in sorted(os.listdir(os.path.join(case, "cbct")))]
    store = subprocess.run(["storescu", "-aec", "DISCTEST", "127.0.0.1", str(DICOM_PORT)] + cbct_files,
                           capture_output=True, text=True)
    check(store.returncode == 0, "storescu sent %d CBCT slices" % len(cbct_files))
    job = wait_for(lambda: disc_jobs()[0] if disc_jobs() else None, 60, "the automatic job")
    job = wait_job(job["ID"])
    content = job["Content"]
    check(job["State"] == "Success", "automatic job succeeded (%s)" % content.get("Error", ""))
    check(content.get("Automatic") is True, "the job says it was automatic")
    for key in ("CT", "CBCT", "Registration", "CorrectedCBCT", "RTSTRUCT", "Metrics", "Parameters",
                "Device", "Seconds"):
        check(key in content, "job content has %s" % key)
    check(content.get("Device") == "cpu", "Device is cpu")
    return content


def test_outputs(case, content, work):
    print("The three outputs exist, validate and overlap the truth")
    reg = get("/instances/%s" % content["Registration"])
    check(get("/series/%s" % reg["ParentSeries"])["MainDicomTags"]["Modality"] == "REG", "REG stored")
    corrected = get("/series/%s" % content["CorrectedCBCT"])
    cbct = get("/series/%s" % content["CBCT"])
    check(len(corrected["Instances"]) == len(cbct["Instances"]),
          "corrected CBCT has one instance per CBCT slice (%d)" % len(corrected["Instances"]))
    check(corrected["ParentStudy"] == cbct["ParentStudy"], "corrected CBCT is in the CBCT's study")

    files = {"reg.dcm": "/instances/%s/file" % content["Registration"],
             "rtstruct.dcm": "/instances/%s/file" % content["RTSTRUCT"],
             "corrected.dcm": "/instances/%s/file" % corrected["Instances"][0]}
    for name, uri in files.items():
        status, data = request("GET", uri)
        path = os.path.join(work, name)
        with open(path, "wb") as f:
            f.write(data)
        errors = dciodvfy_errors(path)
        check(status == 200 and not errors, "%s passes dciodvfy %s" % (name, errors[:3]))

    tool = os.path.join(BUILD, "UnitTests", "Integration", "disc-integration-case")
    result = subprocess.run([tool, "dice", case, os.path.join(work, "rtstruct.dcm")], capture_output=True, text=True)
    if check(result.returncode == 0, "propagated RTSTRUCT can be scored (%s)" % result.stderr.strip()):
        scores = json.loads(result.stdout)
        check(set(scores) == {"Sphere", "Block"}, "both structures were propagated")
        for name, score in scores.items():
            check(score["Dice"] >= DICE_BOUND, "%s Dice %.3f >= %.2f (without registration %.3f)"
                  % (name, score["Dice"], DICE_BOUND, score["DiceWithoutRegistration"]))


def test_rest(content):
    print("REST: synchronous registration, listings and the series link")
    before = len(disc_jobs())
    status, answer = request("POST", "/disc/register", {
        "CT": content["CT"], "CBCT": content["CBCT"], "Synchronous": True,
        "Parameters": {"MaxIterationsPerLevel": 10, "Mode": "demons"}})
    check(status == 200 and "CorrectedCBCT" in answer, "synchronous POST answers the job content")
    check(answer.get("Parameters", {}).get("Mode") == "demons", "request parameters override the defaults")
    check(answer.get("RTSTRUCT") is not None, "the CT's RTSTRUCT was found by default")

    # Forced: the review check may already have registered this content (a repeat would answer it).
    status, answer = request("POST", "/disc/register", {"CT": content["CT"], "CBCT": content["CBCT"],
                                                        "RTSTRUCT": None, "Force": True,
                                                        "Parameters": {"Levels": 1, "MaxIterationsPerLevel": 5}})
    check(status == 200 and set(answer) == {"ID", "Path"} and answer["Path"] == "/jobs/" + answer["ID"],
          "asynchronous POST answers ID and Path")
    job = wait_job(answer["ID"])
    check(job["State"] == "Success" and job["Content"]["RTSTRUCT"] is None, "RTSTRUCT null registers without")

    # Our outputs become stable too: they must not start new automatic jobs.
    time.sleep(4)
    check(len(disc_jobs()) == before + 2, "no automatic job for the plugin's own outputs")

    listing = get("/disc/registrations")
    check(len(listing) == 3, "three registrations listed")
    check([r["Time"] for r in listing] == sorted([r["Time"] for r in listing], reverse=True), "newest first")
    check(len(get("/disc/registrations?cbct=" + content["CBCT"])) == 3, "filter by CBCT")
    check(len(get("/disc/registrations?cbct=" + inputs_checks.UNKNOWN_ID)) == 0, "filter by an unknown CBCT")
    check(len(get("/disc/registrations?patient=DISC-TEST-1")) == 3, "filter by PatientID")
    check(len(get("/series/%s/disc" % content["CBCT"])) == 3, "GET /series/{cbct}/disc")
    check(len(get("/series/%s/disc" % content["CorrectedCBCT"])) == 1, "GET /series/{output}/disc")
    status, _ = request("GET", "/series/unknown/disc")
    check(status == 404, "unknown series link is 404")
    status_answer = get("/disc/status")
    check("Version" in status_answer and "CudaAvailable" in status_answer["Device"], "GET /disc/status")
    status, page = request("GET", "/disc/app")
    check(status == 200 and b"DISC registrations" in page, "GET /disc/app serves the review page")
    status, explorer = request("GET", "/plugins/explorer.js")
    check(status == 200 and b"../disc/app?series=" in explorer, "Orthanc Explorer is extended")


def test_bad_requests(case, content):
    print("Bad requests get 400 with a message")
    other = upload_folder(os.path.join(case, "other-patient"))
    other_series = other[0]["ParentSeries"]
    rtstruct_series = get("/instances/%s" % content["RTSTRUCT"])["ParentSeries"]
    cases = [
        (b"{not json", "not valid JSON"),
        ({"CBCT": content["CBCT"]}, "Missing \"CT\""),
        ({"CT": inputs_checks.UNKNOWN_ID, "CBCT": content["CBCT"]}, "Unknown CT series"),
        ({"CT": rtstruct_series, "CBCT": content["CBCT"]}, "is not a CT"),
        ({"CT": other_series, "CBCT": content["CBCT"], "RTSTRUCT": None}, "different patients"),
        ({"CT": content["CorrectedCBCT"], "CBCT": content["CBCT"]}, "is a DISC output"),
        ({"CT": content["CT"], "CBCT": content["CBCT"], "RTSTRUCT": inputs_checks.UNKNOWN_ID}, "Missing RTSTRUCT"),
        ({"CT": content["CT"], "CBCT": content["CBCT"], "Parameters": {"Levls": 2}}, "Parameters.Levls"),
    ]
    for body, expected in cases:
        status, answer = request("POST", "/disc/register", body)
        message = answer.get("Message", "") if isinstance(answer, dict) else ""
        check(status == 400 and expected in message, "400 naming '%s' (%d: %s)" % (expected, status, message))
    status, _ = request("GET", "/disc/register")
    check(status == 405, "GET on /disc/register is 405")


def test_unusable_series(case, content):
    print("An unusable series fails its job cleanly, with nothing written")
    broken = upload_folder(os.path.join(case, "cbct-broken"))
    # Once stable, the automatic path must skip it (not a CBCT) and say so in /disc/status.
    series = broken[0]["ParentSeries"]
    wait_for(lambda: any(e["Series"] == series for e in get("/disc/status").get("Events", [])), 60,
             "the automatic path's verdict on the broken series")
    jobs_before = len(disc_jobs())
    count = instance_count()
    # Not a CBCT by the rules ("Incomplete scan" by "Acme"): forced, so that its job reads it.
    status, answer = request("POST", "/disc/register", {"CT": content["CT"], "CBCT": broken[0]["ParentSeries"],
                                                        "Force": True})
    check(status == 200, "the request itself is well-formed")
    job = wait_job(answer["ID"])
    error = job["Content"].get("Error", "")
    check(job["State"] == "Failure", "the job failed")
    check("CBCT series" in error and job["Content"].get("ErrorKind") == "BadInput",
          "the error names the CBCT series: %s" % error)
    check(instance_count() == count, "no instance was written")
    check(len(disc_jobs()) == jobs_before + 1, "no automatic job for the non-CBCT series")
    status, answer = request("POST", "/disc/register", {"CT": content["CT"], "CBCT": broken[0]["ParentSeries"],
                                                        "Synchronous": True, "Force": True})
    check(status == 400 and "CBCT series" in answer.get("Message", ""),
          "synchronous request on it answers 400 with the reason (%d)" % status)
    check(instance_count() == count, "still no instance written")
    return broken[0]["ParentSeries"]


def start_endless_job(content):
    """A job that would iterate for hours, once its deformable stage runs."""
    status, answer = request("POST", "/disc/register", {
        "CT": content["CT"], "CBCT": content["CBCT"],
        # No difference threshold (so some voxel always moves) and the longest stopping window: the
        # stopping rule cannot end it before its 100000 iterations.
        "Parameters": {"Levels": 1, "MaxIterationsPerLevel": 100000, "StopEpsilon": 0, "StopWindow": 1000,
                       "IntensityDifferenceThreshold": 0, "Rigid": {"Enabled": False}}})
    job_id = answer["ID"]
    wait_for(lambda: "deformable" in get("/jobs/" + job_id)["Content"].get("Stage", ""), 120, "the DIR stage")
    return job_id


def test_cancel(content):
    print("Cancelling a running job stops the engine within a second or two")
    count = instance_count()
    job_id = start_endless_job(content)
    started = time.time()
    request("POST", "/jobs/%s/cancel" % job_id, b"")
    job = wait_job(job_id, 30)
    elapsed = time.time() - started
    check(job["State"] == "Failure" and job["ErrorCode"] != 0, "job is cancelled (%s)" % job["ErrorDescription"])
    check(elapsed < 3, "stopped %.2f s after the request" % elapsed)
    check(instance_count() == count, "nothing was written")


def main():
    global BUILD
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    BUILD = os.path.abspath(sys.argv[1])
    plugin = os.path.join(BUILD, "Plugin", "libOrthancDISC.so")
    tool = os.path.join(BUILD, "UnitTests", "Integration", "disc-integration-case")
    for needed in (plugin, tool, ORTHANC, shutil.which("storescu"), shutil.which("dciodvfy")):
        if not needed or not os.path.exists(needed):
            print("missing: %s" % needed)
            return 2

    work = tempfile.mkdtemp(prefix="disc-integration-")
    case = os.path.join(work, "case")
    subprocess.run([tool, "make", case], check=True, capture_output=True)
    test_bad_configuration(work, plugin)
    api = sys.modules[__name__]
    outputs_checks.test_reader_on_a_512_wide_grid(api, BUILD, work)

    peer_base = "http://127.0.0.1:%d" % PEER_HTTP_PORT
    peer = start_orthanc(write_peer_configuration(work), os.path.join(work, "peer.log"), peer_base)
    log = os.path.join(work, "orthanc.log")
    process = start_orthanc(write_configuration(work, plugin), log)
    started = time.time()
    try:
        content = test_automatic(case)
        test_outputs(case, content, work)
        outputs_checks.test_registration_object(api, case, content, work)
        outputs_checks.test_corrected_cbct(api, content, work)
        outputs_checks.test_structure_set(api, content)
        outputs_checks.test_forward(api, content, lambda path: get(path, peer_base))
        review_checks.test_review_station(api, content)
        test_rest(content)
        test_bad_requests(case, content)
        broken_series = test_unusable_series(case, content)
        outputs_checks.test_events(api, broken_series, log)
        outputs_checks.test_clipped_structures(api, case, work)
        outputs_checks.test_failed_automatic_job(api, case, log)
        test_cancel(content)
        print("Stopping Orthanc while a registration runs")
        start_endless_job(content)
    except Exception as error:  # a broken step is a failure, never a crash of the runner
        check(False, "unexpected error: %s" % error)
    finally:
        stopping = time.time()
        stop_orthanc(process)
        stop_orthanc(peer)
    check(process.returncode == 0, "Orthanc stopped cleanly in %.1f s (exit code %s)"
          % (time.time() - stopping, process.returncode))
    fault_checks.run(api, BUILD, work, plugin, case)
    soak_checks.run(api, BUILD, work, plugin)
    inputs_checks.run(api, case, work, plugin, HTTP_PORT + 6, DICOM_PORT + 6)
    auth_checks.run(api, case, work, plugin, HTTP_PORT + 14, DICOM_PORT + 14)
    multinode_checks.run(api, BUILD, work, plugin, case)

    with open(log) as f:
        crashes = [l for l in f if re.search(r"Segmentation|terminate called|Aborted", l)]
    check(not crashes, "no crash in the Orthanc log")
    if failures:
        print("%d failure(s) in %.0f s; Orthanc log: %s" % (len(failures), time.time() - started, log))
    else:
        print("all checks passed in %.0f s" % (time.time() - started))
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
