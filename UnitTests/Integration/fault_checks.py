"""Fault injection against a real Orthanc with the plugin (issue #12): for each stage of a job
(rigid, deformable, writing, storing) the job is cancelled and, separately, Orthanc is killed
(SIGKILL, by the PID this script started) and restarted on the same storage; then nothing partial
may be visible, no debris left, the CBCT registered exactly once, and the peer the outputs are
forwarded to ("ForwardTo", a plain Orthanc by C-STORE) holds only committed outputs. Also: a
request and the automation for the same CBCT, a series arriving in two bursts, deleting and
re-sending a CBCT, a CBCT stored just before a stop, SIGTERM during the deformable stage, and a
transfer failing on a peer that is down. Each CBCT is a copy of the synthetic one with new UIDs
(clone_series.py). (The soak is soak_checks.py.)

run(api, build, work, plugin, case) is called by run_integration.py; `api` is that module
(check, request, wait_for, start_orthanc, stop_orthanc). Its own Orthanc takes the ports 4 above
run_integration's, its peer the ports 5 above.
"""

import json
import os
import signal
import subprocess
import time

import processes

HERE = os.path.dirname(os.path.abspath(__file__))
OUTPUT_MARK = 5472  # ResultStore.h
# The small CBCT (36x44x14), registered by the automation: a deformable stage long enough to be
# caught by polling, a job of a few seconds on 2 cores.
PARAMETERS = {"Levels": 1, "MaxIterationsPerLevel": 300, "StopEpsilon": 0, "StopWindow": 1000,
              "Rigid": {"Levels": 1, "IterationsPerLevel": 50, "SamplingFraction": 0.5}}
# The 512x512x14 CBCT, registered by a request (its copies are not taken for CBCTs by the
# automation: manufacturer "Acme"), with a REG on its own grid ("RegGridSpacing": 0, 44 MB):
# rigid, writing and storing take about a second each; few cheap iterations keep the job short.
WIDE = {"Mode": "demons", "Levels": 1, "MaxIterationsPerLevel": 2, "Rigid": {"Enabled": False}}
# The rigid stage on the full-resolution images: the pyramid stage is over in well under a second,
# before polling can see it; both stop on the same cancel flag.
WIDE_RIGID = dict(WIDE, Rigid={"Levels": 1, "IterationsPerLevel": 20, "SamplingFraction": 0.05, "Pyramid": False})
# (stage, its job's Stage text, the parameters of a request for a wide CBCT or None: a small one)
STAGES = [("rigid", "rigid alignment", WIDE_RIGID), ("deformable", "deformable registration", None),
          ("writing", "writing the results", WIDE), ("storing", "storing the results", WIDE)]
JOB_TIMEOUT = 180
PEER = "DISCFAULTPEER"
PEER_OFFSET = 5


class Server:
    """One Orthanc with the plugin on its own ports (`offset` above run_integration's) and storage,
    restarted on the same storage; `disc` adds to (or replaces) its "DISC" settings, `orthanc` to
    Orthanc's."""

    def __init__(self, api, work, plugin, name="faults", offset=4, disc=None, orthanc=None):
        self.api = api
        self.work = work
        self.name = name
        self.http_port = api.HTTP_PORT + offset
        self.base = "http://127.0.0.1:%d" % self.http_port
        self.starts = 0
        self.process = None
        self.config = os.path.join(work, name + ".json")
        settings = {"AutomaticProcessing": True, "Device": "cpu", "ConcurrentJobs": 1, "RegGridSpacing": 0,
                    "Parameters": PARAMETERS}
        settings.update(disc or {})
        config = {"Name": "DISC-" + name, "StorageDirectory": os.path.join(work, name + "-storage"),
                  "IndexDirectory": os.path.join(work, name + "-storage"), "HttpPort": self.http_port,
                  "DicomPort": api.DICOM_PORT + offset, "RemoteAccessAllowed": False,
                  "AuthenticationEnabled": False, "StableAge": 2, "ConcurrentJobs": 2,
                  "JobsHistorySize": 1000, "Plugins": [plugin], "DISC": settings}
        config.update(orthanc or {})
        with open(self.config, "w") as f:
            json.dump(config, f, indent=2)

    def start(self):
        self.starts += 1
        self.log = os.path.join(self.work, "%s-%d.log" % (self.name, self.starts))
        self.process = self.api.start_orthanc(self.config, self.log, self.base)

    def kill(self, sig=signal.SIGKILL):
        return processes.stop(self.process, sig)

    def restart(self, sig=signal.SIGKILL):
        code = self.kill(sig)
        self.start()
        return code

    def request(self, method, path, body=None):
        return self.api.request(method, path, body, base=self.base)

    def get(self, path):
        return self.api.get(path, self.base)

    def jobs_of(self, cbct):
        return [j for j in self.get("/jobs?expand") if j["Type"] == "DISC" and j["Content"].get("CBCT") == cbct]

    def registrations(self, cbct):
        return self.get("/disc/registrations?cbct=" + cbct)


class Peer:
    """A plain Orthanc (no plugin) receiving the fault server's forwarded outputs by C-STORE; the
    same series has the same Orthanc identifier on both (a hash of its DICOM UIDs)."""

    def __init__(self, api, work, offset=PEER_OFFSET):
        self.api = api
        self.base = "http://127.0.0.1:%d" % (api.HTTP_PORT + offset)
        self.log = os.path.join(work, "faults-peer.log")
        self.config = os.path.join(work, "faults-peer.json")
        self.dicom = [PEER, "127.0.0.1", api.DICOM_PORT + offset]
        with open(self.config, "w") as f:
            json.dump({"Name": PEER, "StorageDirectory": os.path.join(work, "faults-peer-storage"),
                       "IndexDirectory": os.path.join(work, "faults-peer-storage"),
                       "HttpPort": api.HTTP_PORT + offset, "DicomPort": api.DICOM_PORT + offset, "DicomAet": PEER,
                       "RemoteAccessAllowed": False, "AuthenticationEnabled": False, "Plugins": []}, f, indent=2)
        self.process = api.start_orthanc(self.config, self.log, self.base)

    def series(self):
        return self.api.get("/series", self.base)

    def stop(self):
        self.api.stop_orthanc(self.process)


class Study:
    """The CT and RTSTRUCT, uploaded once; new CBCTs of the same patient on demand."""

    def __init__(self, server, case, work, peer=None):
        self.server, self.case, self.work, self.peer = server, case, work, peer
        self.sources = set()  # Orthanc series identifiers the checks sent
        self.outputs = set()  # every output series a listed registration ever had
        self.count = 0
        self.ct = self.upload(self.files(os.path.join(case, "ct")))
        self.upload(self.files(os.path.join(case, "rtstruct")))

    @staticmethod
    def files(folder):
        return [os.path.join(folder, n) for n in sorted(os.listdir(folder))]

    def upload(self, files):
        series = None
        for path in files:
            with open(path, "rb") as f:
                status, answer = self.server.request("POST", "/instances", f.read())
            if status != 200:
                raise RuntimeError("upload of %s failed: %s" % (path, answer))
            series = answer["ParentSeries"]
            self.sources.add(series)
        return series

    def new_cbct_files(self, wide=False):
        self.count += 1
        target = os.path.join(self.work, "cbct-copy-%d" % self.count)
        source, extra = ("cbct-wide", ["Acme"]) if wide else ("cbct", [])
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "clone_series.py"), os.path.join(self.case, source),
                        target, str(100 + self.count), ("Wide scan %d" if wide else "CBCT fx%d") % self.count]
                       + extra, check=True)
        return self.files(target)

    def send_cbct(self, parameters=None):
        """A new CBCT: a small one the automation registers, or (with `parameters`) a wide one
        registered by a request."""
        cbct = self.upload(self.new_cbct_files(parameters is not None))
        if parameters is not None:
            self.server.request("POST", "/disc/register", self.request_for(cbct, parameters))
        return cbct

    def request_for(self, cbct, parameters):
        body = {"CT": self.ct, "CBCT": cbct}
        if parameters is not None:
            body.update({"Force": True, "Parameters": parameters})
        return body


def output_series(registration):
    return [registration[k] for k in ("CorrectedCBCT", "RegistrationSeries", "RTSTRUCTSeries") if registration.get(k)]


def check_store(api, server, study, what):
    """Nothing partial visible, no debris: every series is a source or an output of a listed
    registration, every mark says committed, every listed corrected CBCT is complete; the peer
    holds nothing but outputs of registrations listed here (a cancelled or killed job sent none)."""
    at_peer = study.peer.series() if study.peer else []  # before the listing: forwards follow commits
    listed = server.get("/disc/registrations")
    outputs = {}
    for registration in listed:
        for series in output_series(registration):
            outputs[series] = registration
    study.outputs.update(outputs)
    stray, pending = [], []
    for series in server.get("/series"):
        status, mark = server.request("GET", "/series/%s/metadata/%d" % (series, OUTPUT_MARK))
        if status == 200 and mark.get("State") != "committed":
            pending.append(series)
        if series not in study.sources and series not in outputs:
            stray.append(series)
    complete = all(len(server.get("/series/" + r["CorrectedCBCT"])["Instances"]) == r["Metrics"]["CBCTSlices"]
                   for r in listed)
    api.check(not stray and not pending and complete,
              "%s: no partial output, no debris (unlisted %s, pending %s)" % (what, stray, pending))
    if study.peer:
        uncommitted = [series for series in at_peer if series not in study.outputs]
        api.check(not uncommitted, "%s: the peer holds only committed outputs (%d series; others: %s)"
                  % (what, len(at_peer), uncommitted))


def wait_registered(api, server, cbct, what, count=1):
    try:
        api.wait_for(lambda: len(server.registrations(cbct)) >= count and
                     not [j for j in server.jobs_of(cbct) if j["State"] in ("Pending", "Running")],
                     JOB_TIMEOUT, what)
    except RuntimeError as error:
        api.check(False, str(error))
    listed = server.registrations(cbct)
    api.check(len(listed) == count, "%s: %d registration(s) listed (expected %d)" % (what, len(listed), count))
    return listed


def wait_stage(server, cbct, text):
    """The running job of `cbct` once its Stage starts with `text`, or None when it ended first."""
    deadline = time.time() + JOB_TIMEOUT
    job_id = None
    while time.time() < deadline:
        if job_id is None:
            jobs = server.jobs_of(cbct)
            job_id = jobs[0]["ID"] if jobs else None
            time.sleep(0.05)
            continue
        job = server.get("/jobs/" + job_id)
        if job["State"] in ("Success", "Failure"):
            return None
        if job["Content"].get("Stage", "").startswith(text):
            return job_id
        time.sleep(0.005)
    return None


def cancel_in(api, server, study, stage, text, parameters):
    cbct = study.send_cbct(parameters)
    job_id = wait_stage(server, cbct, text)
    if not api.check(job_id is not None, "cancel in %s: the job reached the stage" % stage):
        return
    server.request("POST", "/jobs/%s/cancel" % job_id, b"")
    job = api.wait_for(lambda: (lambda j: j if j["State"] in ("Success", "Failure") else None)(
        server.get("/jobs/" + job_id)), 60, "the cancelled job")
    if job["State"] == "Failure":
        api.check(server.registrations(cbct) == [], "cancel in %s: the cancelled job committed nothing" % stage)
        check_store(api, server, study, "cancel in %s" % stage)
        status, answer = server.request("POST", "/disc/register", study.request_for(cbct, parameters))
        api.check(status == 200 and not answer.get("Existing"), "cancel in %s: a person registers it again" % stage)
    else:  # the cancel came after the commit: the job is a success, and the registration stands
        print("  (cancel in %s came after the commit)" % stage)
    wait_registered(api, server, cbct, "cancel in %s" % stage)
    check_store(api, server, study, "cancel in %s, registered again" % stage)


def kill_in(api, server, study, stage, text, parameters, sig=signal.SIGKILL):
    name = "SIGKILL" if sig == signal.SIGKILL else "SIGTERM"
    cbct = study.send_cbct(parameters)
    job_id = wait_stage(server, cbct, text)
    if not api.check(job_id is not None, "%s in %s: the job reached the stage" % (name, stage)):
        return
    code = server.restart(sig)
    if sig == signal.SIGTERM:
        api.check(code == 0, "%s in %s: Orthanc stopped cleanly (exit code %s)" % (name, stage, code))
    wait_registered(api, server, cbct, "%s in %s, after the restart" % (name, stage))
    # 0 when the job committed before the signal took effect (SIGTERM lets Orthanc end a step).
    jobs = len(server.jobs_of(cbct))
    api.check(jobs <= 1, "%s in %s: at most one job after the restart (%d)" % (name, stage, jobs))
    check_store(api, server, study, "%s in %s" % (name, stage))


def request_and_automation(api, server, study):
    print("A request right after the upload and the automation register once; Force registers again")
    cbct = study.send_cbct()
    status, first = server.request("POST", "/disc/register", {"CT": study.ct, "CBCT": cbct})
    status2, second = server.request("POST", "/disc/register", {"CT": study.ct, "CBCT": cbct})
    api.check(status == 200 and status2 == 200 and second.get("Existing") is True and second["ID"] == first["ID"],
              "a repeat while it runs answers the running job %s" % second)
    time.sleep(4)  # the series became stable: the automation saw it too
    wait_registered(api, server, cbct, "request and automation")
    api.check(len(server.jobs_of(cbct)) == 1, "one job for both (%d)" % len(server.jobs_of(cbct)))
    status, answer = server.request("POST", "/disc/register", {"CT": study.ct, "CBCT": cbct})
    api.check(answer.get("Existing") is True and answer.get("CorrectedCBCT"),
              "a repeat afterwards answers the registration")
    status, answer = server.request("POST", "/disc/register", {"CT": study.ct, "CBCT": cbct, "Force": True})
    api.check(status == 200 and not answer.get("Existing"), "Force submits a new job")
    listed = wait_registered(api, server, cbct, "forced", 2)
    api.check(sorted(r["State"] for r in listed) == ["committed", "superseded"],
              "the forced registration supersedes the first")
    check_store(api, server, study, "request and automation")
    return cbct


def delete_and_resend(api, server, study, cbct):
    print("Deleting the outputs and the CBCT, then sending the CBCT again")
    files = [server.get("/instances/%s/file" % i) for i in server.get("/series/" + cbct)["Instances"]]
    for registration in server.registrations(cbct):
        for series in output_series(registration):
            server.request("DELETE", "/series/" + series)
    api.wait_for(lambda: server.registrations(cbct) == [], 30, "the registrations to go with their outputs")
    api.check(True, "registrations whose outputs were deleted are no longer listed")
    server.request("DELETE", "/series/" + cbct)
    for data in files:
        server.request("POST", "/instances", data)
    wait_registered(api, server, cbct, "the CBCT sent again")
    check_store(api, server, study, "delete and resend")


def two_bursts(api, server, study):
    print("A CBCT arriving in two bursts is registered again when complete")
    files = study.new_cbct_files()
    half = len(files) // 2
    cbct = study.upload(files[:half])
    wait_registered(api, server, cbct, "first burst")
    study.upload(files[half:])
    listed = wait_registered(api, server, cbct, "second burst", 2)
    newest = listed[0]
    api.check(newest["State"] == "committed" and newest["Metrics"]["CBCTSlices"] == len(files) and
              listed[1]["State"] == "superseded", "the complete series supersedes the first burst")
    check_store(api, server, study, "two bursts")


def stored_before_stop(api, server, study):
    print("A CBCT stored less than StableAge before a stop is registered after the restart")
    cbct = study.send_cbct()
    code = server.restart(signal.SIGTERM)
    api.check(code == 0, "Orthanc stopped cleanly right after the upload")
    wait_registered(api, server, cbct, "stored before the stop")
    check_store(api, server, study, "stored before the stop")


def peer_down(api, server, study):
    print("A transfer that fails (the peer is down) leaves the registration committed, its job says so")
    study.peer.stop()
    study.peer = None
    cbct = study.send_cbct()
    listed = wait_registered(api, server, cbct, "peer down")
    jobs = [j for j in server.jobs_of(cbct) if j["State"] == "Success"]
    forward = jobs[0]["Content"].get("Forward", {}) if jobs else {}
    transfer = api.wait_for(lambda: (lambda j: j if j["State"] in ("Success", "Failure") else None)(
        server.get("/jobs/" + forward.get("Job", "none"))), 60, "the transfer job") if forward.get("Job") else {}
    api.check([r["State"] for r in listed] == ["committed"] and forward.get("Submitted") is True and
              transfer.get("State") == "Failure",
              "peer down: committed, the transfer %s submitted and failed (%s)"
              % (forward.get("Job"), transfer.get("ErrorDetails", transfer.get("ErrorDescription"))))

    def listed_event():
        return [e for e in server.get("/disc/status")["Events"]
                if e["Series"] == cbct and e["Outcome"] == "failed" and "not forwarded" in e["Reason"]]
    try:
        events = api.wait_for(listed_event, 30, "the failed transfer in /disc/status")
    except RuntimeError:
        events = []
    api.check(len(events) == 1, "peer down: /disc/status lists the failed transfer once (%s)"
              % (events[0]["Reason"][:160] if events else "nothing"))
    check_store(api, server, study, "peer down")


def run(api, build, work, plugin, case):
    print("Fault injection: cancel and kill -9 in every stage, restarts, repeats")
    started = time.time()
    peer = Peer(api, work)
    server = Server(api, work, plugin, disc={"ForwardTo": PEER}, orthanc={"DicomModalities": {PEER: peer.dicom}})
    server.start()
    try:
        study = Study(server, case, work, peer)
        for stage, text, parameters in STAGES:
            print("Cancel, then SIGKILL, in the %s stage" % stage)
            cancel_in(api, server, study, stage, text, parameters)
            kill_in(api, server, study, stage, text, parameters)
        print("SIGTERM in the deformable stage")
        kill_in(api, server, study, "deformable", "deformable registration", None, signal.SIGTERM)
        cbct = request_and_automation(api, server, study)
        delete_and_resend(api, server, study, cbct)
        two_bursts(api, server, study)
        stored_before_stop(api, server, study)
        peer_down(api, server, study)
    except Exception as error:  # a broken step is a failure, never a crash of the runner
        api.check(False, "fault injection: unexpected error: %s" % error)
    finally:
        server.kill(signal.SIGTERM)
        peer.stop()
    print("fault injection took %.0f s" % (time.time() - started))
