"""Several Orthanc nodes on one PostgreSQL index (issue #17): starts Debian's PostgreSQL server (its
own data directory, 127.0.0.1 only, started and stopped by the PID this script holds) and 3
Orthanc servers with orthanc-postgresql and the plugin, sharing the database and a storage folder,
each with its DISC.NodeId and a short DISC.LeaseSeconds. Checks:
  0. what the claims rest on: of 16 concurrent writers of one metadata over the nodes, with
     If-Match, one wins, when it creates the value and when it changes it;
  1. 12 CBCTs of 6 patients, sent to the nodes in turn (C-STORE-like uploads by REST, automatic
     registration) and each also requested on the next node: each registered exactly once, and
     every node lists all 12 with the node that ran each;
  2. concurrent requests of one CBCT on all 3 nodes (and that node's automation): one job;
  3. kill -9 of the node running a job: another node finishes the registration once the lease ran
     out, with no partial output; the killed node, restarted, does not run it again;
  4. a job cancelled while still pending in Orthanc's queue (no step, no stop callback) is
     recorded cancelled, and not run again after a restart.

run(api, build, work, plugin, case) is called by run_integration.py (`api` is that module); its
nodes take the ports 10 to 12 above run_integration's, PostgreSQL 20 above the HTTP port.
"""

import glob
import json
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
import urllib.error
import urllib.request

import fault_checks
import processes

HERE = os.path.dirname(os.path.abspath(__file__))
PG_INDEX = "/usr/share/orthanc/plugins/libOrthancPostgreSQLIndex.so"  # dpkg -L orthanc-postgresql
NODES = 3
LEASE_SECONDS = 6  # renewed every 2 s: slack for a loaded 2-core machine
# Small jobs (a few seconds on 2 cores): many of them run in this check.
PARAMETERS = {"Levels": 1, "MaxIterationsPerLevel": 20,
              "Rigid": {"Levels": 1, "IterationsPerLevel": 30, "SamplingFraction": 0.5}}
# The job that is killed: a deformable stage long enough to be caught and to outlive the kill.
LONG = {"Levels": 1, "MaxIterationsPerLevel": 150, "StopEpsilon": 0, "StopWindow": 1000,
        "Rigid": {"Enabled": False}}
TIMEOUT = 240
SOURCES = set()  # the series this check sent: any other series must be a listed output


def postgres_binaries():
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/postgres"))
    return os.path.dirname(found[-1]) if found else None


class PostgreSQL:
    """A throw-away PostgreSQL server: initdb in a folder of its own (the test's work folder is
    private to root), trust authentication on 127.0.0.1, removed when stopped."""

    def __init__(self, work, port):
        self.bin = postgres_binaries()
        self.port = port
        self.folder = tempfile.mkdtemp(prefix="disc-pg-")
        self.data = os.path.join(self.folder, "data")
        self.log = os.path.join(work, "pg.log")
        self.process = None
        # The server refuses to run as root: then it runs as Debian's "postgres" user.
        self.user = "postgres" if os.geteuid() == 0 else None

    def start(self):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            if probe.connect_ex(("127.0.0.1", self.port)) == 0:  # the checks would talk to that server
                raise RuntimeError("port %d for PostgreSQL is already in use; set DISC_TEST_HTTP_PORT" % self.port)
        os.makedirs(self.data)
        if self.user:
            shutil.chown(self.folder, self.user)
            shutil.chown(self.data, self.user)
        subprocess.run([os.path.join(self.bin, "initdb"), "-D", self.data, "-A", "trust", "-U", "postgres"],
                       check=True, capture_output=True, user=self.user, cwd="/")
        self.process = subprocess.Popen(
            [os.path.join(self.bin, "postgres"), "-D", self.data, "-p", str(self.port),
             "-c", "listen_addresses=127.0.0.1", "-c", "unix_socket_directories=" + self.data],
            stdout=open(self.log, "w"), stderr=subprocess.STDOUT, user=self.user, cwd="/")
        deadline = time.time() + 60
        while subprocess.run([os.path.join(self.bin, "pg_isready"), "-h", "127.0.0.1", "-p", str(self.port)],
                             capture_output=True).returncode != 0:
            if time.time() > deadline or self.process.poll() is not None:
                raise RuntimeError("PostgreSQL did not start (see %s)" % self.log)
            time.sleep(0.25)
        subprocess.run([os.path.join(self.bin, "createdb"), "-h", "127.0.0.1", "-p", str(self.port), "-U", "postgres",
                        "orthanc"], check=True, capture_output=True)

    def stop(self):
        if self.process is not None:
            processes.stop(self.process, signal.SIGINT)  # "fast" shutdown
        shutil.rmtree(self.folder, ignore_errors=True)


class Node(fault_checks.Server):
    """One Orthanc of the cluster (Server's requests and restarts, its own configuration)."""

    def __init__(self, api, work, plugin, number, pg_port):
        self.api, self.work, self.number = api, work, number
        self.node_id = "node-%d" % number
        self.http_port = api.HTTP_PORT + 10 + number
        self.base = "http://127.0.0.1:%d" % self.http_port
        self.starts, self.process = 0, None
        self.config = os.path.join(work, "node-%d.json" % number)
        with open(self.config, "w") as f:
            json.dump({"Name": "DISC-" + self.node_id, "StorageDirectory": os.path.join(work, "shared-storage"),
                       "IndexDirectory": os.path.join(work, "index-%d" % number), "HttpPort": self.http_port,
                       "DicomPort": api.DICOM_PORT + 10 + number, "DicomAet": "DISCNODE%d" % number,
                       "RemoteAccessAllowed": False, "AuthenticationEnabled": False, "StableAge": 3,
                       "CheckRevisions": True, "ConcurrentJobs": 2, "JobsHistorySize": 1000,
                       "Plugins": [PG_INDEX, plugin],
                       "PostgreSQL": {"EnableIndex": True, "EnableStorage": False, "Host": "127.0.0.1",
                                      "Port": pg_port, "Database": "orthanc", "Username": "postgres",
                                      "Password": "", "Lock": False},
                       "DISC": {"NodeId": self.node_id, "LeaseSeconds": LEASE_SECONDS, "Device": "cpu",
                                "ConcurrentJobs": 1, "AutomaticProcessing": True, "Parameters": PARAMETERS}},
                      f, indent=2)

    def start(self):
        self.starts += 1
        self.log = os.path.join(self.work, "%s-%d.log" % (self.node_id, self.starts))
        self.process = self.api.start_orthanc(self.config, self.log, self.base)

    def upload(self, files):
        series = None
        for path in files:
            with open(path, "rb") as f:
                status, answer = self.request("POST", "/instances", f.read())
            if status != 200:
                raise RuntimeError("upload of %s to %s failed: %s" % (path, self.node_id, answer))
            series = answer["ParentSeries"]
            SOURCES.add(series)
        return series


def clone(case, work, source, patient, series=None):
    target = os.path.join(work, "mn-%s-%s-%s" % (patient, source, series[0] if series else "same"))
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "clone_patient.py"), os.path.join(case, source), target,
                    patient] + ([str(series[0]), series[1]] if series else []), check=True)
    return [os.path.join(target, n) for n in sorted(os.listdir(target))]


def jobs_of(nodes, cbct):
    return [(n, j) for n in nodes if n.process.poll() is None for j in n.jobs_of(cbct)]


def wait_once(api, nodes, cbct, what, count=1):
    """Waits until `cbct` has `count` registrations and no job of it runs anywhere."""
    try:
        api.wait_for(lambda: len(nodes[0].registrations(cbct)) >= count and
                     not [j for _, j in jobs_of(nodes, cbct) if j["State"] in ("Pending", "Running")],
                     TIMEOUT, what)
    except RuntimeError as error:
        api.check(False, str(error))
    return nodes[0].registrations(cbct)


def revisions_have_one_winner(api, nodes, series, trials=5, writers=16):
    print("Orthanc's revisions on PostgreSQL: one of %d concurrent writers wins" % writers)
    never = '"0-d41d8cd98f00b204e9800998ecf8427e"'  # as OrthancStore's "only if absent"

    def race(index, etag):
        barrier, results = threading.Barrier(writers), []

        def write(n):
            req = urllib.request.Request("%s/series/%s/metadata/%d" % (nodes[n % NODES].base, series, index),
                                         data=("writer %d" % n).encode(), method="PUT", headers={"If-Match": etag})
            barrier.wait()
            try:
                with urllib.request.urlopen(req, timeout=60) as answer:
                    results.append((answer.status, answer.headers.get("ETag"), n))
            except urllib.error.HTTPError as error:
                results.append((error.code, None, n))
        threads = [threading.Thread(target=write, args=(n,)) for n in range(writers)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return [r for r in results if r[0] == 200], sorted(set(r[0] for r in results))
    for trial in range(trials):
        index = 6000 + trial  # user metadata the plugin does not use
        created, codes = race(index, never)
        ok = len(created) == 1 and codes == [200, 409]
        if ok:
            changed, codes = race(index, created[0][1])
            _, stored = nodes[1].request("GET", "/series/%s/metadata/%d" % (series, index))
            ok = len(changed) == 1 and codes == [200, 409] and stored == ("writer %d" % changed[0][2]).encode()
        if not api.check(ok, "trial %d: one writer created, one changed the value (%s)" % (trial, codes)):
            return


def exactly_once(api, nodes, case, work):
    print("12 CBCTs of 6 patients sent over 3 nodes, each also requested on the next: each registered once")
    cbcts = []
    for p in range(6):
        patient = "DISC-MN-%d" % p
        home = nodes[p % NODES]
        ct = home.upload(clone(case, work, "ct", patient))
        home.upload(clone(case, work, "rtstruct", patient))
        for c in range(2):
            receiver = nodes[(p + c) % NODES]
            cbct = receiver.upload(clone(case, work, "cbct", patient, (200 + c, "CBCT fx%d" % (c + 1))))
            status, answer = nodes[(p + c + 1) % NODES].request("POST", "/disc/register", {"CT": ct, "CBCT": cbct})
            api.check(status == 200, "request of CBCT %d.%d on another node (%d %s)" % (p, c, status, answer))
            cbcts.append(cbct)
    started = time.time()
    for cbct in cbcts:
        wait_once(api, nodes, cbct, "CBCT %s" % cbct[:8])
    elapsed = time.time() - started
    # Exactly once per content: a CBCT whose upload paused longer than StableAge (a loaded machine)
    # is registered on its first part too, then superseded: still one job per registration, one
    # registration per key, one committed per CBCT.
    # The other nodes see a registration once they have read the change log (about a second).
    def same_everywhere():
        found = [sorted((r["Entry"], r.get("Node")) for r in n.get("/disc/registrations") if r["CBCT"] in cbcts)
                 for n in nodes]
        return found if all(f == found[0] for f in found) else None
    try:
        api.wait_for(same_everywhere, 30, "every node to list the same registrations")
    except RuntimeError as error:
        api.check(False, str(error))
    listings = [node.get("/disc/registrations") for node in nodes]
    jobs = {c: [n.node_id for n, j in jobs_of(nodes, c) if j["State"] == "Success"] for c in cbcts}
    good = True
    for cbct in cbcts:
        listed = [r for r in listings[0] if r["CBCT"] == cbct]
        keys = [r["Key"] for r in listed]
        good = good and len(set(keys)) == len(keys) == len(jobs[cbct]) and \
            [r["State"] for r in listed].count("committed") == 1
    api.check(good, "one job per registration, one registration per content, one committed per CBCT (jobs %s)"
              % sorted(len(j) for j in jobs.values()))
    entries = sorted((r["Entry"], r.get("Node")) for r in listings[0] if r["CBCT"] in cbcts)
    for node, listing in zip(nodes, listings):
        mine = sorted((r["Entry"], r.get("Node")) for r in listing if r["CBCT"] in cbcts)
        api.check(mine == entries and all(n in [x.node_id for x in nodes] for _, n in mine),
                  "%s lists the same %d registrations, each with the node that ran it" % (node.node_id, len(mine)))
    ran = sorted(set(n for _, n in entries))
    print("  %d CBCTs registered in %.0f s after the last upload, by %s" % (len(cbcts), elapsed, ", ".join(ran)))
    return cbcts


def concurrent_claims(api, nodes, case, work):
    print("Concurrent requests of one CBCT on all nodes: one winner")
    patient = "DISC-MN-RACE"
    ct = nodes[0].upload(clone(case, work, "ct", patient))
    nodes[0].upload(clone(case, work, "rtstruct", patient))
    cbct = nodes[0].upload(clone(case, work, "cbct", patient, (300, "CBCT race")))
    answers = []
    barrier = threading.Barrier(NODES)

    def claim(node):
        barrier.wait()
        answers.append(node.request("POST", "/disc/register", {"CT": ct, "CBCT": cbct}))
    threads = [threading.Thread(target=claim, args=(n,)) for n in nodes]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    winners = [a for s, a in answers if s == 200 and not a.get("Existing")]
    api.check(len(answers) == NODES and all(s == 200 for s, _ in answers) and len(winners) == 1,
              "all %d requests answered, one of them new (%s)" % (NODES, answers))
    listed = wait_once(api, nodes, cbct, "the raced CBCT")
    jobs = jobs_of(nodes, cbct)
    api.check(len(listed) == 1 and len(jobs) == 1, "one registration, one job over all nodes (%d, %d)"
              % (len(listed), len(jobs)))


def kill_running_node(api, nodes, case, work):
    print("kill -9 of the node running a job: another node finishes it after the lease")
    patient = "DISC-MN-KILL"
    victim = nodes[1]
    ct = victim.upload(clone(case, work, "ct", patient))
    victim.upload(clone(case, work, "rtstruct", patient))
    cbct = victim.upload(clone(case, work, "cbct", patient, (400, "CBCT kill")))
    status, answer = victim.request("POST", "/disc/register", {"CT": ct, "CBCT": cbct, "Parameters": LONG})
    if not api.check(status == 200 and "ID" in answer, "the request on %s started a job (%s)"
                     % (victim.node_id, answer)):
        return
    job_id = fault_checks.wait_stage(victim, cbct, "deformable registration")
    if not api.check(job_id is not None, "the job on %s reached the deformable stage" % victim.node_id):
        return
    victim.kill(signal.SIGKILL)
    killed = time.time()
    survivors = [n for n in nodes if n is not victim]
    listed = wait_once(api, survivors, cbct, "the registration of the killed node")
    api.check(len(listed) == 1 and listed[0].get("Node") not in ("", victim.node_id),
              "registered once, by %s, %.0f s after the kill (lease %d s)"
              % (listed[0].get("Node") if listed else None, time.time() - killed, LEASE_SECONDS))
    api.check(len(listed) == 1 and listed[0]["Parameters"]["MaxIterationsPerLevel"] == LONG["MaxIterationsPerLevel"],
              "the taken-over job ran the request's parameters")
    victim.start()
    time.sleep(LEASE_SECONDS + 2)  # time for a wrong resubmission to show
    api.check(victim.jobs_of(cbct) == [] and len(victim.registrations(cbct)) == 1,
              "%s, restarted, does not run it again and lists it" % victim.node_id)
    fault_checks.check_store(api, victim, type("Sent", (), {"sources": SOURCES, "peer": None, "outputs": {}}), "after the kill")


def cancelled_while_pending(api, nodes, case, work):
    print("A job cancelled while pending in Orthanc's queue is recorded, not run after a restart")
    node = nodes[2]
    patient = "DISC-MN-PENDING"
    ct = node.upload(clone(case, work, "ct", patient))
    node.upload(clone(case, work, "rtstruct", patient))
    cbct = node.upload(clone(case, work, "cbct", patient, (500, "CBCT pending")))
    jobs = []
    for n in range(3):  # Orthanc runs 2 jobs at once ("ConcurrentJobs"): the third waits, pending
        parameters = dict(LONG, MaxIterationsPerLevel=LONG["MaxIterationsPerLevel"] + n)
        status, answer = node.request("POST", "/disc/register", {"CT": ct, "CBCT": cbct, "Force": True,
                                                                 "Parameters": parameters})
        jobs.append(answer.get("ID"))
    pending = node.get("/jobs/%s" % jobs[2])["State"]
    for job_id in reversed(jobs):
        node.request("POST", "/jobs/%s/cancel" % job_id, b"")
    if not api.check(pending == "Pending", "the third job was pending when cancelled (%s)" % pending):
        return

    def entry_state():
        status, entries = node.request("GET", "/series/%s/metadata/5471" % cbct)  # kCbctRegistrationsMetadata
        states = [e["State"] for e in entries if e.get("Job") == jobs[2]] if status == 200 else []
        return states[0] if states and states[0] == "cancelled" else None
    try:
        api.wait_for(entry_state, 30, "the pending job's entry to be cancelled")
        api.check(True, "the entry of the job cancelled while pending is cancelled")
    except RuntimeError as error:
        api.check(False, str(error))
    node.restart(signal.SIGKILL)
    time.sleep(LEASE_SECONDS + 2)  # time for a wrong resubmission or take-over to show
    running = [j for _, j in jobs_of(nodes, cbct) if j["State"] in ("Pending", "Running")]
    api.check(not running and node.registrations(cbct) == [],
              "after a restart nothing of it runs and nothing is listed (%d running)" % len(running))


def run(api, build, work, plugin, case):
    print("Several nodes on one PostgreSQL index")
    started = time.time()
    if not (postgres_binaries() and os.path.exists(PG_INDEX)):
        api.check(False, "PostgreSQL server or orthanc-postgresql missing (Resources/Scripts/install-deps.sh)")
        return
    pg = PostgreSQL(work, api.HTTP_PORT + 20)
    nodes = []
    try:
        pg.start()
        for number in range(NODES):
            nodes.append(Node(api, work, plugin, number, pg.port))
            nodes[-1].start()  # one after the other: the first creates the schema
        cbcts = exactly_once(api, nodes, case, work)
        revisions_have_one_winner(api, nodes, cbcts[0])
        concurrent_claims(api, nodes, case, work)
        kill_running_node(api, nodes, case, work)
        cancelled_while_pending(api, nodes, case, work)
    except Exception as error:  # a broken step is a failure, never a crash of the runner
        api.check(False, "multi-node: unexpected error: %s" % error)
    finally:
        for node in nodes:
            if node.process is not None and node.process.poll() is None:
                node.kill(signal.SIGTERM)
        pg.stop()
    print("multi-node checks took %.0f s" % (time.time() - started))
