"""Integration checks of what the plugin's outputs are worth downstream (issue #16), called by
run_integration.py with its helpers (`api`: request, get, check, wait_for, wait_job, disc_jobs):
the REG read by an independent reader (reg_reader.py, from PS3.3 C.20.3) on a 512-wide grid
and on the plugin's own REG, the corrected CBCT's attributes, the propagated RTSTRUCT's approval,
references and clipping on a CBCT whose field of view cuts a structure, the delivery to a peer,
and the automation events."""

import json
import math
import os
import subprocess

READER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reg_reader.py")
PYTHON_WITH_PYDICOM = "/usr/bin/python3"  # Debian's, with python3-pydicom and python3-numpy
REG_GRID_SPACING = 4.0  # the plugin's default "RegGridSpacing" (mm)
INTERPOLATION_P95_BOUND = 0.2  # mm, issue #16
INTERPOLATION_MAX_BOUND = 0.5
POINTS_ON_PADDING_BOUND = 0.02
KEPT_TAGS = ["PatientPosition", "KVP", "AcquisitionDate", "AcquisitionTime", "BodyPartExamined", "StationName",
             "Manufacturer", "PatientID", "StudyInstanceUID", "FrameOfReferenceUID", "ImageOrientationPatient",
             "PixelSpacing"]


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def percentile(values, share):
    ordered = sorted(values)
    return ordered[max(0, math.ceil(share * len(ordered)) - 1)]


def map_points(reg_path, points, work, name):
    path = os.path.join(work, name + "-points.json")
    with open(path, "w") as f:
        json.dump({"CbctPoints": points}, f)
    result = subprocess.run([PYTHON_WITH_PYDICOM, READER, "map", reg_path, path], capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError("reg_reader.py failed: " + result.stderr.strip()[-500:])
    return json.loads(result.stdout)


def dciodvfy_counts(path):
    result = subprocess.run(["dciodvfy", path], capture_output=True, text=True)
    lines = (result.stdout + result.stderr).splitlines()
    return (len([l for l in lines if l.startswith("Error")]), len([l for l in lines if l.startswith("Warning")]))


def save(api, uri, path):
    status, data = api.request("GET", uri)
    if status != 200:
        raise RuntimeError("GET %s answered %d" % (uri, status))
    with open(path, "wb") as f:
        f.write(data)
    return path


def tags(api, instance):
    return api.get("/instances/%s/tags?simplify" % instance)


def test_reader_on_a_512_wide_grid(api, build, work):
    print("Independent reader (PS3.3 C.20.3-1) on a 512x512x32 REG of a known field, %.0f mm grid" % REG_GRID_SPACING)
    tool = os.path.join(build, "UnitTests", "Integration", "disc-output-metrics")
    for variant in ("two-frames", "shared-frame"):
        folder = os.path.join(work, "reg-case-" + variant)
        command = [tool, "reg-case", folder, str(REG_GRID_SPACING)] + (["shared-frame"] if variant == "shared-frame" else [])
        subprocess.run(command, check=True, capture_output=True)
        with open(os.path.join(folder, "points.json")) as f:
            case = json.load(f)
        reg = os.path.join(folder, "reg0000.dcm")
        mapped = map_points(reg, case["CbctPoints"], work, variant)
        errors = [distance(p, q) for p, q in zip(mapped["SourcePoints"], case["CtPoints"])]
        p95, worst = percentile(errors, 0.95), max(errors)
        api.check(p95 <= INTERPOLATION_P95_BOUND and worst <= INTERPOLATION_MAX_BOUND,
                  "%s: reader vs the engine's full field over %d points: mean %.3f, p95 %.3f, max %.3f mm"
                  % (variant, len(errors), sum(errors) / len(errors), p95, worst))
        frames = [item["SourceFrame"] for item in mapped["Items"]]
        api.check(len(frames) == len(set(frames)) == (1 if variant == "shared-frame" else 2),
                  "%s: one Deformable Registration item per source frame (%d items)" % (variant, len(frames)))
        nodes = mapped["GridDimensions"][0] * mapped["GridDimensions"][1] * mapped["GridDimensions"][2]
        size = os.path.getsize(reg)
        api.check(max(mapped["GridResolution"]) <= REG_GRID_SPACING + 1e-6 and size <= 12 * nodes + 200000,
                  "%s: grid %s at %s mm, %.1f MB" % (variant, mapped["GridDimensions"],
                                                     ["%.2f" % r for r in mapped["GridResolution"]], size / 1e6))


def test_registration_object(api, case, content, work):
    print("The plugin's REG, read independently, maps CBCT points onto the CT anatomy")
    with open(os.path.join(case, "cbct-wide.json")) as f:
        shift = json.load(f)["ShiftMm"]  # the study's CBCT anatomy is the CT's moved by this
    reg_path = save(api, "/instances/%s/file" % content["Registration"], os.path.join(work, "plugin-reg.dcm"))
    # Points of the CT anatomy (structure centres and body points), seen on the CBCT moved by `shift`.
    ct_points = [[6, 5, 0], [-23, -2, 0], [0, 0, 0], [20, -10, 5], [-10, 15, -5], [10, 20, 3]]
    cbct_points = [[p[a] + shift[a] for a in range(3)] for p in ct_points]
    mapped = map_points(reg_path, cbct_points, work, "plugin")
    errors = [distance(p, q) for p, q in zip(mapped["SourcePoints"], ct_points)]
    unregistered = distance(shift, [0, 0, 0])
    api.check(max(errors) < 2.0 and sum(errors) / len(errors) < unregistered / 3,
              "CT points found within %.2f mm (mean %.2f; %.2f without registration)"
              % (max(errors), sum(errors) / len(errors), unregistered))
    api.check(len(mapped["Items"]) == 1, "CT and CBCT share their frame: one item (%d)" % len(mapped["Items"]))


def test_corrected_cbct(api, content, work):
    print("The corrected CBCT keeps what still describes the image")
    cbct = api.get("/series/%s" % content["CBCT"])
    corrected = api.get("/series/%s" % content["CorrectedCBCT"])
    source = tags(api, cbct["Instances"][0])
    sources = {tags(api, i)["SOPInstanceUID"]: i for i in cbct["Instances"]}
    derived = tags(api, corrected["Instances"][0])
    same = sources.get(derived["SourceImageSequence"][0]["ReferencedSOPInstanceUID"])
    api.check(same is not None, "its Source Image Sequence names a CBCT slice")
    original = tags(api, same) if same else source
    for tag in KEPT_TAGS:
        api.check(derived.get(tag) == original.get(tag) and original.get(tag) not in (None, ""),
                  "%s kept (%s)" % (tag, derived.get(tag)))
    api.check(derived.get("ImagePositionPatient") == original.get("ImagePositionPatient"), "same slice position")
    number = int(source["SeriesNumber"])
    api.check(derived["SeriesNumber"] == str(92000 + number % 1000), "series number %s" % derived["SeriesNumber"])
    api.check(source["SeriesDescription"] in derived["SeriesDescription"] and derived["SeriesDescription"].startswith("DISC corrected CBCT"),
              "series description: %s" % derived["SeriesDescription"])
    api.check(derived["ImageType"].startswith("DERIVED\\SECONDARY"), "image type %s" % derived["ImageType"])
    api.check(derived.get("ContributingEquipmentSequence", [{}])[0].get("Manufacturer") == "DISC-Orthanc",
              "DISC is listed as contributing (processing) equipment")
    source_path = save(api, "/instances/%s/file" % same, os.path.join(work, "source-cbct.dcm"))
    derived_path = save(api, "/instances/%s/file" % corrected["Instances"][0], os.path.join(work, "derived-cbct.dcm"))
    source_counts, derived_counts = dciodvfy_counts(source_path), dciodvfy_counts(derived_path)
    api.check(derived_counts[0] == 0 and derived_counts[1] <= source_counts[1],
              "dciodvfy: %d errors, %d warnings (source: %d warnings)" % (derived_counts + (source_counts[1],)))


def contour_points(api, instance, rtstruct_tags):
    """{ROI name: [[x, y, z], ...]} of an RTSTRUCT (Contour Data read raw: /tags leaves long values out)."""
    names = {roi["ROINumber"]: roi["ROIName"] for roi in rtstruct_tags["StructureSetROISequence"]}
    points = {}
    for r, roi in enumerate(rtstruct_tags["ROIContourSequence"]):
        values = []
        for c in range(len(roi.get("ContourSequence", []))):
            status, data = api.request("GET", "/instances/%s/content/3006-0039/%d/3006-0040/%d/3006-0050" % (instance, r, c))
            numbers = [float(v) for v in data.decode().strip("\x00 ").split("\\")]
            values += [numbers[i:i + 3] for i in range(0, len(numbers), 3)]
        points[names[roi["ReferencedROINumber"]]] = values
    return points


def observations(rtstruct_tags):
    names = {roi["ROINumber"]: roi["ROIName"] for roi in rtstruct_tags["StructureSetROISequence"]}
    return {names[o["ReferencedROINumber"]]: o for o in rtstruct_tags["RTROIObservationsSequence"]}


def test_structure_set(api, content):
    print("The propagated RTSTRUCT is unapproved, names its source and says what it kept")
    rt = tags(api, content["RTSTRUCT"])
    source = tags(api, content["SourceRTSTRUCT"])
    api.check(rt.get("ApprovalStatus") == "UNAPPROVED", "Approval Status UNAPPROVED")
    api.check(rt["StructureSetLabel"] == "DISC PROPAGATED", "label %s" % rt["StructureSetLabel"])
    api.check("'%s'" % source["StructureSetLabel"] in rt["StructureSetDescription"] and "UNAPPROVED" in rt["StructureSetDescription"],
              "description: %s" % rt["StructureSetDescription"])
    predecessor = rt.get("PredecessorStructureSetSequence", [{}])[0].get("ReferencedSOPInstanceUID")
    api.check(predecessor == source["SOPInstanceUID"], "Predecessor Structure Set Sequence names the source")
    for name, observation in observations(rt).items():
        api.check(observation.get("ROIObservationLabel") == "PROPAGATED", "%s: observation %s" % (name, observation.get("ROIObservationLabel")))


def test_clipped_structures(api, case, work):
    print("A 512-wide CBCT whose field of view cuts a structure: REG grid and clipped contours")
    with open(os.path.join(case, "cbct-wide.json")) as f:
        wide = json.load(f)
    folder = os.path.join(case, "cbct-wide")
    uploaded = []
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as f:
            status, answer = api.request("POST", "/instances", f.read())
        uploaded.append(answer)
    series = uploaded[0]["ParentSeries"]
    job = api.wait_for(lambda: next((j for j in api.disc_jobs() if j["Content"].get("CBCT") == series), None), 60,
                       "the automatic job of the wide CBCT")
    job = api.wait_job(job["ID"], 600)
    content = job["Content"]
    if not api.check(job["State"] == "Success", "automatic job on the 512x512x14 CBCT (%s)" % content.get("Error", "")):
        return

    reg = tags(api, content["Registration"])
    first = tags(api, api.get("/series/%s" % series)["Instances"][0])
    rows, columns = [float(v) for v in first["PixelSpacing"].split("\\")]  # between rows, between columns

    def nodes(voxels, spacing):
        # The fewest nodes spanning the first to the last voxel centre at most REG_GRID_SPACING apart.
        if spacing >= REG_GRID_SPACING:
            return voxels
        return math.ceil((voxels - 1) * spacing / REG_GRID_SPACING - 1e-9) + 1
    expected = [nodes(512, columns), nodes(512, rows), nodes(14, 3.0)]
    grid = reg["DeformableRegistrationSequence"][-1]["DeformableRegistrationGridSequence"][0]
    dimensions = [int(v) for v in grid["GridDimensions"].split("\\")]
    api.check(dimensions == expected, "REG grid %s for a 512x512x14 CBCT (expected %s)" % (dimensions, expected))
    reg_path = save(api, "/instances/%s/file" % content["Registration"], os.path.join(work, "wide-reg.dcm"))
    size = os.path.getsize(reg_path)
    api.check(size <= 12 * dimensions[0] * dimensions[1] * dimensions[2] + 200000,
              "REG of %.2f MB (the full grid would be %.1f MB)" % (size / 1e6, 12 * 512 * 512 * 14 / 1e6))

    rt = tags(api, content["RTSTRUCT"])
    centre, radius = wide["FieldOfViewCentre"], wide["FieldOfViewRadiusMm"]
    origin = [float(v) for v in first["ImagePositionPatient"].split("\\")]
    spacing = columns  # square pixels
    metrics = {m["Name"]: m for m in content["Metrics"]["Structures"]}
    notes = observations(rt)
    for name, points in contour_points(api, content["RTSTRUCT"], rt).items():
        on_padding = 0
        for p in points:
            # The nearest voxel centre, and whether the CBCT reconstructed it.
            i, j = round((p[0] - origin[0]) / spacing), round((p[1] - origin[1]) / spacing)
            k = round((p[2] - origin[2]) / 3.0)
            x, y = origin[0] + i * spacing, origin[1] + j * spacing
            on_padding += not (0 <= k < 14 and math.hypot(x - centre[0], y - centre[1]) <= radius)
        share = on_padding / max(1, len(points))
        api.check(points and share <= POINTS_ON_PADDING_BOUND,
                  "%s: %d contour points, %.1f%% on padding" % (name, len(points), 100 * share))
        kept = metrics[name]["ShareOfVolumeInFieldOfView"]
        label = notes[name].get("ROIObservationLabel", "")
        if name == "Sphere":
            api.check(label == "PROPAGATED" and kept > 0.995, "Sphere lies inside: %s (%.3f kept)" % (label, kept))
        else:
            api.check(label == "CLIPPED %d%%" % math.floor(100 * kept) and kept < 0.9,
                      "%s is cut at the field of view: %s, metrics %.3f" % (name, label, kept))


def test_forward(api, content, peer):
    print("The committed outputs are forwarded to the peer named by ForwardTo, by a job of Orthanc's")
    forward = content.get("Forward", {})
    api.check(forward.get("Submitted") is True and forward.get("Via") == "modality" and forward.get("Job"),
              "job content: Forward %s" % json.dumps(forward)[:300])
    transfer = api.wait_job(forward.get("Job", "none"), 120)
    api.check(transfer["Type"] == "DicomModalityStore" and transfer["State"] == "Success",
              "the transfer job %s: %s %s" % (forward.get("Job"), transfer["Type"], transfer["State"]))
    expected = {api.get("/series/%s" % content[key])["MainDicomTags"]["SeriesInstanceUID"]
                for key in ("CorrectedCBCT", "RegistrationSeries", "RTSTRUCTSeries")}
    received = {peer("/series/%s" % s)["MainDicomTags"]["SeriesInstanceUID"] for s in peer("/series")}
    api.check(expected <= received, "the peer holds the REG, the corrected CBCT and the RTSTRUCT")
    corrected = api.get("/series/%s" % content["CorrectedCBCT"])
    peer_series = [s for s in peer("/series") if peer("/series/%s" % s)["MainDicomTags"]["SeriesInstanceUID"]
                   == corrected["MainDicomTags"]["SeriesInstanceUID"]]
    api.check(peer_series and len(peer("/series/%s" % peer_series[0])["Instances"]) == len(corrected["Instances"]),
              "every corrected slice arrived")


def test_events(api, broken_series, log_path):
    print("Skipped automatic registrations are listed with their reason and logged as warnings")
    events = api.get("/disc/status").get("Events", [])
    mine = [e for e in events if e["Series"] == broken_series]
    api.check(mine and mine[0]["Outcome"] == "skipped" and "not a CBCT" in mine[0]["Reason"],
              "/disc/status lists the broken series: %s" % (mine[0]["Reason"] if mine else "nothing"))
    with open(log_path) as f:
        warnings = [l for l in f if l.startswith("W") and broken_series in l and "not a CBCT" in l]
    api.check(len(warnings) >= 1, "the Orthanc log has a WARNING line for it")


def test_failed_automatic_job(api, case, log_path):
    print("A failed automatic registration is listed with its reason")
    folder = os.path.join(case, "cbct-gap")
    uploaded = []
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as f:
            uploaded.append(api.request("POST", "/instances", f.read())[1])
    series = uploaded[0]["ParentSeries"]
    job = api.wait_for(lambda: next((j for j in api.disc_jobs() if j["Content"].get("CBCT") == series), None), 60,
                       "the automatic job of the CBCT with a gap")
    job = api.wait_job(job["ID"], 120)
    api.check(job["State"] == "Failure", "its job failed (%s)" % job["Content"].get("Error", "")[:80])
    events = [e for e in api.get("/disc/status")["Events"] if e["Series"] == series]
    api.check(events and events[0]["Outcome"] == "failed" and "missing slice" in events[0]["Reason"],
              "/disc/status lists it as failed: %s" % (events[0]["Reason"][:100] if events else "nothing"))
    with open(log_path) as f:
        errors = [l for l in f if l.startswith("E") and series in l and "failed" in l]
    api.check(len(errors) >= 1, "the Orthanc log has an ERROR line for it")
