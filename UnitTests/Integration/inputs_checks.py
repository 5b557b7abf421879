"""Bad inputs against a real Orthanc (#12), table-driven: each row is a request and what it must
get (an HTTP status and a message, or a job that fails with a reason), and after each row
nothing was written and Orthanc still answers. A forward that cannot be submitted ("ForwardTo" a
peer Orthanc does not know) leaves the registration committed and says why. Then the bounded
synchronous wait: three synchronous requests of an endless job answer 202 with the job to poll
instead of holding Orthanc's HTTP threads; and, restarted with a long DISC.SynchronousTimeout,
SIGTERM while two synchronous requests wait answers them 503 at once and Orthanc exits.

run() starts its own Orthanc (the ports it is given, 3 HTTP threads, a 2 s
DISC.SynchronousTimeout, no automatic processing) on its own storage. The series that need
changed DICOM (shifted, flat, truncated pixels, a renamed DISC output) are written as copies
with new UIDs by this file run as a script with Debian's python3 (pydicom); the sources are
never changed.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import processes

PYTHON_WITH_PYDICOM = "/usr/bin/python3"
ENDLESS = {"Levels": 1, "MaxIterationsPerLevel": 100000, "StopEpsilon": 0, "StopWindow": 1000,
           "IntensityDifferenceThreshold": 0, "Rigid": {"Enabled": False}}
UNKNOWN_ID = "0123abcd-0123abcd-0123abcd-0123abcd-0123abcd"
NO_PEER = "NOWHERE"  # "ForwardTo" a name Orthanc knows no modality or DICOMweb server by
# The SynchronousTimeout of the stop check: far longer than the bound it checks Orthanc exits in.
# (ENDLESS still converges on the small case, after about 1200 iterations, 9 s here: without the
# wake-up Orthanc then exits too, but the waiting clients only see their connection closed, so
# the 503 answers are what this check rests on.)
LONG_SYNCHRONOUS_TIMEOUT = 600
STOP_BOUND = 60


class Server:
    """run_integration's helpers bound to this module's Orthanc."""

    def __init__(self, api, base):
        self.api, self.base = api, base

    def request(self, method, path, body=None):
        return self.api.request(method, path, body, base=self.base)

    def get(self, path):
        return self.api.get(path, base=self.base)

    def alive(self):
        try:
            return "Version" in self.get("/system")
        except Exception:
            return False

    def instances(self):
        return self.get("/statistics")["CountInstances"]

    def jobs(self):
        return [j for j in self.get("/jobs?expand") if j["Type"] == "DISC"]

    def wait_job(self, job_id, timeout=240):
        def finished():
            job = self.get("/jobs/" + job_id)
            return job if job["State"] in ("Success", "Failure") else None
        return self.api.wait_for(finished, timeout, "job " + job_id)

    def upload(self, folder):
        ids = []
        for name in sorted(os.listdir(folder)):
            with open(os.path.join(folder, name), "rb") as f:
                status, answer = self.request("POST", "/instances", f.read())
            if status != 200:
                raise RuntimeError("upload of %s failed: %s" % (name, answer))
            ids.append(answer)
        return ids[0]["ParentSeries"]


def derive(mode, source, target):
    """Writes a changed copy of every file of `source` into `target` (Debian's python3)."""
    result = subprocess.run([PYTHON_WITH_PYDICOM, os.path.abspath(__file__), mode, source, target],
                            capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError("deriving %s failed: %s" % (mode, result.stderr.strip()[-500:]))
    return target


def write_configuration(work, plugin, http_port, dicom_port, synchronous_timeout=2):
    config = {"Name": "DISC-inputs", "StorageDirectory": os.path.join(work, "inputs-storage"),
              "IndexDirectory": os.path.join(work, "inputs-storage"), "HttpPort": http_port,
              "DicomPort": dicom_port, "RemoteAccessAllowed": False, "AuthenticationEnabled": False,
              "HttpThreadsCount": 3, "ConcurrentJobs": 4, "JobsHistorySize": 200, "Plugins": [plugin],
              "DISC": {"AutomaticProcessing": False, "Device": "cpu", "ConcurrentJobs": 4,
                       "SynchronousTimeout": synchronous_timeout, "ForwardTo": NO_PEER}}
    path = os.path.join(work, "inputs-orthanc.json")
    with open(path, "w") as f:
        json.dump(config, f, indent=2)
    return path


def expect_nothing_written(api, server, before, what):
    api.check(server.instances() == before, "%s: nothing written" % what)
    api.check(server.alive(), "%s: Orthanc alive" % what)


def bad_request_rows(ids, fast):
    """(what, method, path, body, status, text in the message); `ids` names the stored series."""
    ct, cbct, rt = ids["ct"], ids["cbct"], ids["rtstruct"]
    pair = {"CT": ct, "CBCT": cbct}

    def with_(**extra):
        body = dict(pair)
        body.update(extra)
        return body

    deep = b'{"CT":' + b"[" * 200 + b"]" * 200 + b"}"
    rows = [
        ("not JSON", b"{not json", 400, "not valid JSON"),
        ("empty body", b"", 400, "not valid JSON"),
        ("array body", b"[1, 2]", 400, "JSON object"),
        ("null body", b"null", 400, "not valid JSON"),
        ("string body", b'"CT"', 400, "not valid JSON"),
        ("duplicate key", b'{"CT": "a", "CT": "b"}', 400, "not valid JSON"),
        ("unterminated", b'{"CT": ', 400, "not valid JSON"),
        ("trailing garbage", json.dumps(pair).encode() + b" trailing", 400, "not valid JSON"),
        ("not UTF-8", b'{"CT": "\xff\xfe"}', 400, ""),
        ("NaN", b'{"Priority": NaN}', 400, "not valid JSON"),
        ("200 levels deep", deep, 400, "levels deep"),
        ("100000 open brackets", b"[" * 100000, 400, "bytes"),
        ("17 levels deep", b'{"a":' * 17 + b"1" + b"}" * 17, 400, "levels deep"),
        ("1 MB body", json.dumps(with_(Parameters={"Mode": "x" * 1000000})).encode(), 400, "bytes"),
        ("60 KB key", with_(**{"k" * 60000: 1}), 400, "(60000 bytes)"),
        ("60 KB CT", {"CT": "c" * 60000, "CBCT": cbct}, 400, "(60000 bytes)"),
        ("60 KB parameter key", with_(Parameters={"p" * 60000: 1}), 400, "(60000 bytes)"),
        ("short ID", {"CT": "0000", "CBCT": cbct}, 400, "must be an Orthanc identifier"),
        ("ID with ?", {"CT": ct + "?expand", "CBCT": cbct}, 400, "must be an Orthanc identifier"),
        ("ID with NUL", {"CT": ct + "\u0000", "CBCT": cbct}, 400, "\\x00"),
        ("ID with a path", {"CT": "../patients", "CBCT": cbct}, 400, "must be an Orthanc identifier"),
        ("upper-case ID", {"CT": ct.upper(), "CBCT": cbct}, 400, "must be an Orthanc identifier"),
        ("unknown CT", {"CT": UNKNOWN_ID, "CBCT": cbct}, 400, "Unknown CT series"),
        ("unknown CBCT", {"CT": ct, "CBCT": UNKNOWN_ID}, 400, "Unknown CBCT series"),
        ("patient ID as CT", {"CT": ids["patient"], "CBCT": cbct}, 400, "Unknown CT series"),
        ("study ID as CT", {"CT": ids["study"], "CBCT": cbct}, 400, "Unknown CT series"),
        ("CT a number", {"CT": 3, "CBCT": cbct}, 400, "\"CT\" must be"),
        ("CT empty", {"CT": "", "CBCT": cbct}, 400, "\"CT\" must be"),
        ("CT null", {"CT": None, "CBCT": cbct}, 400, "\"CT\" must be"),
        ("CT a list", {"CT": [ct], "CBCT": cbct}, 400, "\"CT\" must be"),
        ("CBCT missing", {"CT": ct}, 400, "Missing \"CBCT\""),
        ("short RTSTRUCT", with_(RTSTRUCT="0000"), 400, "must be an Orthanc identifier"),
        ("unknown RTSTRUCT", with_(RTSTRUCT=UNKNOWN_ID), 400, "Missing RTSTRUCT"),
        ("RTSTRUCT a number", with_(RTSTRUCT=4), 400, "\"RTSTRUCT\" must be"),
        ("CT slice as RTSTRUCT", with_(RTSTRUCT=ids["ct-instance"]), 400, "Missing RTSTRUCT"),
        ("propagated RTSTRUCT as RTSTRUCT", with_(RTSTRUCT=ids["output-rtstruct"]), 400, "does not reference the CT"),
        ("unknown key", with_(Cbct=cbct), 400, "Unknown key \"Cbct\""),
        ("unknown parameter", with_(Parameters={"Levls": 2}), 400, "Parameters.Levls"),
        ("Levels 0", with_(Parameters={"Levels": 0}), 400, "Parameters.Levels"),
        ("Levels 99", with_(Parameters={"Levels": 99}), 400, "Parameters.Levels"),
        ("negative iterations", with_(Parameters={"MaxIterationsPerLevel": -1}), 400, "MaxIterationsPerLevel"),
        ("unknown mode", with_(Parameters={"Mode": "magic"}), 400, "Mode"),
        ("60 KB mode", with_(Parameters={"Mode": "m" * 60000}), 400, "(60000 bytes)"),
        ("unknown device", with_(Parameters={"Device": "tpu"}), 400, "Device"),
        ("sigma as text", with_(Parameters={"SmoothingSigma": "3"}), 400, "SmoothingSigma"),
        ("histogram bins", with_(Parameters={"Rigid": {"HistogramBins": 100000}}), 400, "HistogramBins"),
        ("overlap above 1", with_(Parameters={"Plausibility": {"MinimumOverlap": 2}}), 400, "MinimumOverlap"),
        ("negative rigid bound", with_(Parameters={"Plausibility": {"MaxRigidCorrection": -5}}), 400,
         "MaxRigidCorrection"),
        ("Parameters a list", with_(Parameters=[]), 400, "Parameters must be a JSON object"),
        ("Synchronous as text", with_(Synchronous="yes"), 400, "Synchronous"),
        ("fractional priority", with_(Priority=1.5), 400, "Priority"),
        ("huge priority", with_(Priority=10 ** 9), 400, "Priority"),
        ("Force as text", with_(Force="yes"), 400, "\"Force\" must be"),
        ("CT and CBCT swapped", {"CT": cbct, "CBCT": ct}, 400, "looks like a CBCT"),
        ("CT and CBCT the same", {"CT": ct, "CBCT": ct, "Force": True}, 400, "same series"),
        ("a CT as CBCT", {"CT": ct, "CBCT": ids["cbct-broken"]}, 400, "not recognised as a CBCT"),
        ("other patient's CT", {"CT": ids["other-patient"], "CBCT": cbct, "RTSTRUCT": None}, 400,
         "different patients"),
        ("RTSTRUCT series as CT", {"CT": ids["rtstruct-series"], "CBCT": cbct}, 400, "is not a CT"),
        ("REG as CBCT", {"CT": ct, "CBCT": ids["output-reg-series"]}, 400, "is not a CT (modality \"REG\")"),
        ("corrected CBCT as CBCT", {"CT": ct, "CBCT": ids["output-corrected"]}, 400, "is a DISC output"),
        ("corrected CBCT as CBCT, forced", {"CT": ct, "CBCT": ids["output-corrected"], "Force": True}, 400,
         "is a DISC output"),
        ("corrected CBCT as CT", {"CT": ids["output-corrected"], "CBCT": cbct, "RTSTRUCT": None}, 400,
         "is a DISC output"),
        ("renamed DISC output (Contributing Equipment)", {"CT": ct, "CBCT": ids["renamed-output"], "Force": True,
                                                          "RTSTRUCT": None}, 400,
         "is a DISC output (Contributing Equipment"),
    ]
    table = [(what, "POST", "/disc/register", body, status, text) for what, body, status, text in rows]
    table += [
        ("GET /disc/register", "GET", "/disc/register", None, 405, ""),
        ("cbct filter not an ID", "GET", "/disc/registrations?cbct=nothing", None, 400, "?cbct="),
        ("cbct filter with %3F", "GET", "/disc/registrations?cbct=%s%%3F" % UNKNOWN_ID, None, 400, "?cbct="),
        ("patient filter of 300 characters", "GET", "/disc/registrations?patient=" + "p" * 300, None, 400,
         "?patient="),
        ("series link, not an ID", "GET", "/series/unknown/disc", None, 404, "Unknown series"),
        ("series link, unknown ID", "GET", "/series/%s/disc" % UNKNOWN_ID, None, 404, "Unknown series"),
    ]
    return table


def job_failure_rows(ids, fast):
    """(what, body, text of the job's Error): well-formed requests whose job must fail."""
    ct, cbct = ids["ct"], ids["cbct"]
    return [
        ("CBCT 2 m away in the CT's frame", {"CT": ct, "CBCT": ids["far-same-frame"], "Parameters": fast},
         "share their frame of reference"),
        ("rigid result beyond the bound", {"CT": ct, "CBCT": cbct, "Parameters": dict(
            fast, Plausibility={"MaxRigidCorrection": 0.01})}, "implausible rigid result"),
        ("overlap below the bound", {"CT": ct, "CBCT": ids["shifted-81"], "Parameters": dict(
            fast, Rigid={"Enabled": False}, Plausibility={"MinimumOverlap": 0.9})}, "hardly overlap"),
        ("flat CBCT", {"CT": ct, "CBCT": ids["flat"], "Parameters": fast}, "is flat"),
        ("pixel data shorter than Rows x Columns", {"CT": ct, "CBCT": ids["short-pixels"], "Parameters": fast},
         "Pixel Data holds"),
        ("60000 rows", {"CT": ct, "CBCT": ids["huge-rows"], "Parameters": fast}, "at most 4096 per side"),
    ]


def success_rows(ids, fast):
    """Frames far apart still register: the rigid stage starts from the aligned centres."""
    return [
        ("CBCT 81 mm away in its own frame", {"CT": ids["ct"], "CBCT": ids["shifted-81"], "Parameters": fast}),
        ("CBCT 2 m away in its own frame", {"CT": ids["ct"], "CBCT": ids["far-own-frame"], "Parameters": fast}),
    ]


def check_bounded_wait(api, server, ids):
    print("Synchronous requests answer 202 after DISC.SynchronousTimeout, holding no HTTP thread")
    answers = []

    def post():
        answers.append(server.request("POST", "/disc/register", {"CT": ids["ct"], "CBCT": ids["cbct"],
                                                                  "Synchronous": True, "Force": True,
                                                                  "Parameters": ENDLESS}))
    threads = [threading.Thread(target=post) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    api.check(len(answers) == 3 and all(status == 202 for status, _ in answers),
              "three synchronous requests answer 202 (%s)" % [status for status, _ in answers])
    job_ids = [a.get("ID") for _, a in answers if isinstance(a, dict)]
    api.check(all(a.get("Path") == "/jobs/%s" % a.get("ID") for _, a in answers if isinstance(a, dict)),
              "each answer names the job to poll")
    api.check(server.alive(), "GET /system answers while the three jobs run")
    api.check(all(server.get("/jobs/" + j)["State"] == "Running" for j in job_ids), "the jobs go on running")
    for job_id in job_ids:
        server.request("POST", "/jobs/%s/cancel" % job_id, b"")
    for job_id in job_ids:
        server.wait_job(job_id, 60)


def check_forward_not_submitted(api, server, content):
    print("A forward that cannot be submitted leaves the registration committed, and says why")
    forward = content.get("Forward", {})
    api.check(forward.get("Submitted") is False and NO_PEER in forward.get("Error", ""),
              "the job's Forward names the unknown peer: %s" % json.dumps(forward)[:200])
    listed = server.get("/disc/registrations?cbct=" + content["CBCT"])
    api.check([r["State"] for r in listed if r["CorrectedCBCT"] == content["CorrectedCBCT"]] == ["committed"],
              "the registration stands")
    events = [e for e in server.get("/disc/status")["Events"] if e["Series"] == content["CBCT"]]
    api.check(any(e["Outcome"] == "failed" and "not forwarded to " + NO_PEER in e["Reason"] for e in events),
              "/disc/status lists the failed forward")


def check_stop_while_waiting(api, server, process, ids):
    print("SIGTERM while synchronous requests wait (DISC.SynchronousTimeout %d s): answered 503, Orthanc exits"
          % LONG_SYNCHRONOUS_TIMEOUT)
    answers = []

    def post():
        try:
            answers.append(server.request("POST", "/disc/register", {
                "CT": ids["ct"], "CBCT": ids["cbct"], "Synchronous": True, "Force": True, "Parameters": ENDLESS}))
        except OSError as error:
            answers.append((None, str(error)))  # the server went away under the request
    # Two of the three HTTP threads wait; the third answers the polling.
    threads = [threading.Thread(target=post, daemon=True) for _ in range(2)]
    running = len([j for j in server.jobs() if j["State"] == "Running"])
    for t in threads:
        t.start()
    api.wait_for(lambda: len([j for j in server.jobs() if j["State"] == "Running"]) >= running + 2, 60,
                 "two running jobs")
    started = time.time()
    processes.stop(process, signal.SIGTERM, STOP_BOUND)
    elapsed = time.time() - started
    for t in threads:
        t.join(10)
    api.check(process.returncode == 0, "Orthanc exited on SIGTERM within %d s (exit code %s after %.1f s, no SIGKILL)"
              % (STOP_BOUND, process.returncode, elapsed))
    statuses = [status for status, _ in answers]
    api.check(statuses == [503, 503] and all(a.get("ID") and "resumes" in a.get("Message", "")
                                             for _, a in answers if isinstance(a, dict)),
              "both waiting requests were answered 503 with their job (%s)" % [str(a)[:120] for a in answers])


def stored_ids(server, case_ids, content):
    ids = dict(case_ids)
    series = server.get("/series/" + ids["ct"])
    ids["study"] = series["ParentStudy"]
    ids["patient"] = server.get("/studies/" + ids["study"])["ParentPatient"]
    ids["ct-instance"] = series["Instances"][0]
    ids["rtstruct"] = server.get("/series/" + ids["rtstruct-series"])["Instances"][0]
    ids["output-corrected"] = content["CorrectedCBCT"]
    ids["output-reg-series"] = content["RegistrationSeries"]
    ids["output-rtstruct"] = content["RTSTRUCT"]
    return ids


def run(api, case, work, plugin, http_port, dicom_port):
    print("Bad inputs (#12): each answered as the table says, nothing written, Orthanc alive")
    base = "http://127.0.0.1:%d" % http_port
    server = Server(api, base)
    logs = [os.path.join(work, "inputs-orthanc-%d.log" % n) for n in (1, 2)]
    process = api.start_orthanc(write_configuration(work, plugin, http_port, dicom_port), logs[0], base)
    fast = api.FAST_PARAMETERS
    try:
        case_ids = {name: server.upload(os.path.join(case, name))
                    for name in ("ct", "cbct", "other-patient", "cbct-broken")}
        case_ids["rtstruct-series"] = server.upload(os.path.join(case, "rtstruct"))
        status, answer = server.request("POST", "/disc/register", {"CT": case_ids["ct"], "CBCT": case_ids["cbct"],
                                                                   "Parameters": fast})
        content = server.wait_job(answer["ID"])["Content"]
        api.check("CorrectedCBCT" in content, "a first registration gives outputs to misuse (%s)"
                  % content.get("Error", ""))
        ids = stored_ids(server, case_ids, content)

        corrected = os.path.join(work, "inputs-corrected")
        os.makedirs(corrected, exist_ok=True)
        for n, instance in enumerate(server.get("/series/%s" % ids["output-corrected"])["Instances"]):
            with open(os.path.join(corrected, "%04d.dcm" % n), "wb") as f:
                f.write(server.request("GET", "/instances/%s/file" % instance)[1])
        cbct = os.path.join(case, "cbct")
        for name, mode, source in (("shifted-81", "shift-81-own-frame", cbct),
                                   ("far-same-frame", "shift-2m-same-frame", cbct),
                                   ("far-own-frame", "shift-2m-own-frame", cbct),
                                   ("flat", "flat", cbct), ("short-pixels", "short-pixels", cbct),
                                   ("huge-rows", "huge-rows", cbct), ("renamed-output", "rename", corrected)):
            ids[name] = server.upload(derive(mode, source, os.path.join(work, "inputs-" + name)))

        for what, method, path, body, status, text in bad_request_rows(ids, fast):
            before, jobs = server.instances(), len(server.jobs())
            got, answer = server.request(method, path, body)
            message = answer.get("Message", "") if isinstance(answer, dict) else ""
            api.check(got == status and text in message and len(message) < 600,
                      "%s: %d naming '%s' (%d: %s)" % (what, status, text, got, message[:160]))
            api.check(len(server.jobs()) == jobs, "%s: no job" % what)
            expect_nothing_written(api, server, before, what)

        for what, body, text in job_failure_rows(ids, fast):
            before = server.instances()
            status, answer = server.request("POST", "/disc/register", body)
            job = server.wait_job(answer["ID"]) if status == 200 else {"State": "answered %d" % status,
                                                                         "Content": answer}
            error = job["Content"].get("Error", "")
            api.check(job["State"] == "Failure" and text in error and "0x" not in error,
                      "%s: the job fails naming '%s' (%s: %s)" % (what, text, job["State"], error[:200]))
            expect_nothing_written(api, server, before, what)

        for what, body in success_rows(ids, fast):
            status, answer = server.request("POST", "/disc/register", body)
            job = server.wait_job(answer["ID"])
            api.check(job["State"] == "Success", "%s: registered (%s)" % (what, job["Content"].get("Error", "")))
        check_forward_not_submitted(api, server, job["Content"])

        check_bounded_wait(api, server, ids)
        api.stop_orthanc(process)
        process = api.start_orthanc(write_configuration(work, plugin, http_port, dicom_port, LONG_SYNCHRONOUS_TIMEOUT),
                                    logs[1], base)
        check_stop_while_waiting(api, server, process, ids)
    except Exception as error:  # a broken step is a failure, never a crash of the runner
        api.check(False, "bad inputs: unexpected error: %s" % error)
    finally:
        api.stop_orthanc(process)
    for log in logs:
        if os.path.exists(log):
            with open(log) as f:
                api.check(not [l for l in f if "Segmentation" in l or "terminate called" in l],
                          "bad inputs: no crash in %s" % os.path.basename(log))


def write_derived(mode, source, target):
    """The DICOM side of derive(), run by Debian's python3."""
    import numpy
    import pydicom
    from pydicom.uid import generate_uid
    os.makedirs(target, exist_ok=True)
    series_uid, frame_uid = generate_uid(), generate_uid()
    for name in sorted(os.listdir(source)):
        ds = pydicom.dcmread(os.path.join(source, name))
        ds.SeriesInstanceUID = series_uid
        ds.SOPInstanceUID = generate_uid()
        ds.file_meta.MediaStorageSOPInstanceUID = ds.SOPInstanceUID
        ds.SeriesDescription = "CBCT " + mode
        if mode.startswith("shift"):
            shift = 81.0 if "81" in mode else 2000.0
            position = [float(v) for v in ds.ImagePositionPatient]
            position[0] += shift
            if "2m" in mode:
                position[1] += shift
            ds.ImagePositionPatient = position
            if "own-frame" in mode:
                ds.FrameOfReferenceUID = frame_uid
        elif mode == "flat":
            ds.PixelData = numpy.full((ds.Rows, ds.Columns), 1000, dtype=numpy.uint16).tobytes()
        elif mode == "short-pixels":
            ds.Rows = ds.Rows * 4
        elif mode == "huge-rows":
            ds.Rows = 60000
        elif mode == "rename":  # another system renamed it and made it ORIGINAL: only the equipment tells
            ds.SeriesDescription = "CBCT fx1 renamed"
            ds.ImageType = ["ORIGINAL", "PRIMARY", "AXIAL"]
        ds.save_as(os.path.join(target, name))


if __name__ == "__main__":
    write_derived(*sys.argv[1:4])
