"""The soak (#12): 20 CBCT arrivals of 10 patients over two restarts of Orthanc on the same
storage, a kill -9 while jobs run and a SIGTERM while jobs run; in the end each CBCT is registered
exactly once: one committed registration, three output series (REG, corrected CBCT, RTSTRUCT)
marked committed, and no series but the sources and those outputs (no debris, nothing pending).

run(api, build, work, plugin) is called by run_integration.py; `api` is that module. Its Orthanc
(fault_checks.Server, automatic processing) takes the ports 8 above run_integration's. Each
patient is a synthetic study of its own (disc-integration-case patients), its second CBCT a copy
with new UIDs (clone_series.py); the tiny images and fault_checks.PARAMETERS make a job of about a
second whose deformable stage polling can catch: each signal comes while a job is in it, so that
the restart must resubmit at least that registration.
"""

import os
import re
import signal
import subprocess
import time

import fault_checks

PATIENTS = 10
# Sent in three batches: Orthanc is killed during the first batch's jobs, stopped during the second's.
BATCHES = (7, 7, 6)
BATCH_TIMEOUT = 120  # seconds for a batch's first registrations
SOAK_TIMEOUT = 300   # seconds for every registration after the last restart


class Sources:
    """What fault_checks.check_store needs: the series the soak sent, the outputs it saw."""

    def __init__(self):
        self.sources, self.outputs, self.peer = set(), set(), None


def files(folder):
    return [os.path.join(folder, n) for n in sorted(os.listdir(folder))]


def upload(server, sources, folder):
    series = None
    for path in files(folder):
        with open(path, "rb") as f:
            status, answer = server.request("POST", "/instances", f.read())
        if status != 200:
            raise RuntimeError("upload of %s failed: %s" % (path, answer))
        series = answer["ParentSeries"]
    sources.sources.add(series)
    return series


def arrivals(build, work):
    """The CBCT folders in the order they arrive: each patient's first CBCT, then each one's second."""
    folder = os.path.join(work, "soak-patients")
    subprocess.run([os.path.join(build, "UnitTests", "Integration", "disc-integration-case"), "patients", folder,
                    str(PATIENTS)], check=True, capture_output=True)
    patients = [os.path.join(folder, "patient-%d" % k) for k in range(1, PATIENTS + 1)]
    seconds = []
    for patient in patients:
        target = os.path.join(patient, "cbct-2")
        subprocess.run(["/usr/bin/python3", os.path.join(fault_checks.HERE, "clone_series.py"),
                        os.path.join(patient, "cbct"), target, "2", "CBCT fx2"], check=True)
        seconds.append(target)
    return patients, [os.path.join(p, "cbct") for p in patients] + seconds


def active_jobs(server):
    return len([j for j in server.get("/jobs?expand") if j["Type"] == "DISC" and j["State"] in ("Pending", "Running")])


def in_deformable_stage(server):
    return [j for j in server.get("/jobs?expand") if j["Type"] == "DISC" and j["State"] == "Running" and
            j["Content"].get("Stage", "").startswith("deformable")]


def wait_for_progress(api, server, committed, what):
    """Waits until two more registrations committed and a job is in its deformable stage."""
    try:
        api.wait_for(lambda: len(server.get("/disc/registrations")) >= committed + 2 and in_deformable_stage(server),
                     BATCH_TIMEOUT, what)
    except RuntimeError as error:
        api.check(False, str(error))


def resubmitted(server):
    """How many interrupted registrations the last start resubmitted (its start-up log line), None
    before the start-up recovery logged it."""
    with open(server.log) as f:
        found = re.findall(r"(\d+) interrupted registrations resubmitted", f.read())
    return int(found[-1]) if found else None


def outputs_by_cbct(server):
    """{CBCT series: [(output series, mark state)]} from the output marks (metadata 5472)."""
    found = {}
    for series in server.get("/series"):
        status, mark = server.request("GET", "/series/%s/metadata/%d" % (series, fault_checks.OUTPUT_MARK))
        if status == 200 and isinstance(mark, dict):
            found.setdefault(mark.get("CBCT"), []).append((series, mark.get("State")))
    return found


def run(api, build, work, plugin):
    print("Soak: %d CBCT arrivals of %d patients over a kill -9 and a SIGTERM while jobs run"
          % (sum(BATCHES), PATIENTS))
    started = time.time()
    server = fault_checks.Server(api, work, plugin, name="soak", offset=8)
    server.start()
    sources = Sources()
    cbcts = []
    try:
        patients, folders = arrivals(build, work)
        for patient in patients:
            upload(server, sources, os.path.join(patient, "ct"))
            upload(server, sources, os.path.join(patient, "rtstruct"))
        batches = [folders[:BATCHES[0]], folders[BATCHES[0]:BATCHES[0] + BATCHES[1]],
                   folders[BATCHES[0] + BATCHES[1]:]]
        for n, (batch, sig) in enumerate(zip(batches, (signal.SIGKILL, signal.SIGTERM, None))):
            committed = len(server.get("/disc/registrations"))
            cbcts += [upload(server, sources, folder) for folder in batch]
            if sig is None:
                break
            name = "kill -9" if sig == signal.SIGKILL else "SIGTERM"
            wait_for_progress(api, server, committed, "batch %d's first registrations" % (n + 1))
            before = len(server.get("/disc/registrations"))
            running = active_jobs(server)  # after `before`: a job ending in between counts as finished
            code = server.restart(sig)
            api.wait_for(lambda: resubmitted(server) is not None, 60, "the start-up recovery")
            after = len(server.get("/disc/registrations"))
            # kill -9 ends every job where it is; a SIGTERM lets Orthanc finish the running step
            # (a whole registration) first, so its jobs are either committed by then or resubmitted.
            finished = 0 if sig == signal.SIGKILL else after - before
            api.check(running > 0 and resubmitted(server) >= 1 if sig == signal.SIGKILL
                      else running > 0 and finished + resubmitted(server) >= running,
                      "soak: %s while %d job(s) ran or waited: %d registration(s) committed, %d finished during "
                      "the stop, %d resubmitted at the start" % (name, running, after, finished, resubmitted(server)))
            if sig == signal.SIGTERM:
                api.check(code == 0, "soak: Orthanc stopped cleanly on SIGTERM (exit code %s)" % code)
        try:
            api.wait_for(lambda: all(server.registrations(c) for c in cbcts) and active_jobs(server) == 0,
                         SOAK_TIMEOUT, "every soak CBCT to be registered")
        except RuntimeError as error:
            api.check(False, str(error))

        listed = {c: server.registrations(c) for c in cbcts}
        once = [c for c in cbcts if [r["State"] for r in listed[c]] == ["committed"]]
        api.check(len(once) == len(cbcts), "soak: %d of %d CBCTs have exactly one registration, committed (others: %s)"
                  % (len(once), len(cbcts), {c[:8]: [r["State"] for r in listed[c]] for c in cbcts if c not in once}))
        outputs = outputs_by_cbct(server)
        three = [c for c in cbcts if len(outputs.get(c, [])) == 3 and all(s == "committed" for _, s in outputs[c])]
        others = {c[:8]: outputs.get(c, []) for c in cbcts if c not in three}
        api.check(len(three) == len(cbcts), "soak: %d of %d CBCTs have exactly three output series, committed "
                  "(others: %s)" % (len(three), len(cbcts), others))
        api.check(not set(outputs) - set(cbcts), "soak: no output of another series")
        fault_checks.check_store(api, server, sources, "soak")
    except Exception as error:  # a broken step is a failure, never a crash of the runner
        api.check(False, "soak: unexpected error: %s" % error)
    finally:
        server.kill(signal.SIGTERM)
    print("soak took %.0f s" % (time.time() - started))
