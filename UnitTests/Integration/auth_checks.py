"""The review decision's user under Orthanc's authentication (issue #13).

An Orthanc of its own ("AuthenticationEnabled": true, one "RegisteredUsers" entry, loopback only)
registers the integration case's CT and CBCT; a decision posted as that user is stored in the REG's
metadata 1024 with that user, and the review routes refuse requests without credentials.
Called by run_integration.py as run(api, case, work, plugin, http_port, dicom_port).
"""

import base64
import json
import os
import subprocess
import urllib.error

USER, PASSWORD = "physicist", "review-check-only"


def request(api, base, method, path, body=None, user=USER, password=PASSWORD):
    """run_integration's request, with Basic credentials unless `user` is None."""
    token = base64.b64encode(("%s:%s" % (user, password)).encode()).decode()
    headers = {} if user is None else {"Authorization": "Basic " + token}
    return api.request(method, path, body, base=base, headers=headers)


def write_configuration(work, plugin, http_port, dicom_port):
    config = {"Name": "DISC-auth", "StorageDirectory": os.path.join(work, "auth-storage"),
              "IndexDirectory": os.path.join(work, "auth-storage"), "HttpPort": http_port,
              "DicomPort": dicom_port, "RemoteAccessAllowed": False, "AuthenticationEnabled": True,
              "RegisteredUsers": {USER: PASSWORD}, "Plugins": [plugin],
              "DISC": {"AutomaticProcessing": False, "Device": "cpu"}}
    path = os.path.join(work, "auth-orthanc.json")
    with open(path, "w") as f:
        json.dump(config, f, indent=2)
    return path


def upload(api, base, folder):
    ids = []
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as f:
            status, answer = request(api, base, "POST", "/instances", f.read())
        if status != 200:
            raise RuntimeError("upload of %s failed: %s" % (name, answer))
        ids.append(answer)
    return ids[0]["ParentSeries"]


def run(api, case, work, plugin, http_port, dicom_port):
    print("Review decision under Orthanc's authentication: the stored decision names the HTTP user")
    base = "http://127.0.0.1:%d" % http_port
    config = write_configuration(work, plugin, http_port, dicom_port)
    api.require_free_ports(config)
    log_path = os.path.join(work, "auth-orthanc.log")
    with open(log_path, "w") as log:
        process = subprocess.Popen([api.ORTHANC, "--verbose", config], stdout=log, stderr=subprocess.STDOUT)
    try:
        def up():
            if process.poll() is not None:
                raise RuntimeError("Orthanc exited with %d (see %s)" % (process.returncode, log_path))
            try:
                return request(api, base, "GET", "/system")[0] == 200
            except (urllib.error.URLError, ConnectionError):
                return False
        api.wait_for(up, 60, "the authenticating Orthanc to start")
        status, _ = request(api, base, "GET", "/disc/review", user=None)
        api.check(status == 401, "without credentials the review list answers 401 (%d)" % status)
        status, _ = request(api, base, "GET", "/disc/review", password="wrong")
        api.check(status == 401, "with a wrong password it answers 401 (%d)" % status)

        ct, cbct = upload(api, base, os.path.join(case, "ct")), upload(api, base, os.path.join(case, "cbct"))
        status, answer = request(api, base, "POST", "/disc/register", {"CT": ct, "CBCT": cbct, "RTSTRUCT": None,
                                                                  "Parameters": api.FAST_PARAMETERS})
        if not api.check(status == 200 and "ID" in answer, "a registration starts as %s (%s)" % (USER, answer)):
            return

        def finished():
            job = request(api, base, "GET", "/jobs/" + answer["ID"])[1]
            return job if job["State"] in ("Success", "Failure") else None
        job = api.wait_for(finished, 240, "the registration under authentication")
        if not api.check(job["State"] == "Success", "it succeeds (%s)" % job["Content"].get("Error", "")):
            return
        registration = job["Content"]["Registration"]
        decision = {"Decision": "approved", "Comment": "checked under authentication"}
        status, _ = request(api, base, "POST", "/disc/review/%s/decision" % registration, decision, user=None)
        api.check(status == 401, "a decision without credentials is refused (%d)" % status)
        status, answer = request(api, base, "POST", "/disc/review/%s/decision" % registration, decision)
        api.check(status == 200 and answer.get("User") == USER, "the decision answers User %r (%s)" % (USER, answer))
        status, stored = request(api, base, "GET", "/instances/%s/metadata/1024" % registration)
        api.check(status == 200 and isinstance(stored, dict) and stored.get("User") == USER
                  and stored.get("Decision") == "approved",
                  "the decision stored in the REG's metadata 1024 carries the user: %s" % (stored,))
        listed = [r for r in request(api, base, "GET", "/disc/review")[1] if r["Registration"] == registration]
        api.check(len(listed) == 1 and listed[0]["Decision"] == stored, "the list shows that decision and user")
    except Exception as error:  # a broken step is a failure, never a crash of the runner
        api.check(False, "authentication: unexpected error: %s" % error)
    finally:
        api.stop_orthanc(process)
