"""End-to-end check of the review station (/disc/app) in headless Chromium (devtools.py).

Called by run_integration.py once the automatic registration (with its RTSTRUCT) exists, as
test_review_station(api, content). Every view is rendered and its pixels measured in the page:
not blank, the checkerboard alternates its two sources, a structure's contour colour lies where
the propagated RTSTRUCT puts it; scrolling changes the image; a decision is stored in Orthanc and
read back; the patient name (with <script>) shows as text; no console errors. Screenshots go to
BUILD/review-screenshots.
"""

import json
import os
import statistics
import time
import urllib.request

import devtools

# Pixel helpers evaluated in the page: an image's RGBA pixels through a canvas (same origin).
HELPERS = r"""
window.__disc = {
  async pixels(src) {
    const img = new Image();
    img.src = src;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    return g.getImageData(0, 0, c.width, c.height);
  },
  async stats(src) {
    const d = await this.pixels(src);
    let sum = 0, sum2 = 0;
    const colours = new Set();
    for (let p = 0; p < d.data.length; p += 4) {
      const v = (d.data[p] + d.data[p + 1] + d.data[p + 2]) / 3;
      sum += v; sum2 += v * v;
      colours.add((d.data[p] << 16) | (d.data[p + 1] << 8) | d.data[p + 2]);
    }
    const n = d.data.length / 4, mean = sum / n;
    return {width: d.width, height: d.height, mean: mean, std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)),
            colours: colours.size};
  },
  async checker(src, tile) {
    const a = await this.pixels(src.replace(/view=[a-z]+-/, "view=cbct&was="));
    const view = /view=checker-([a-z]+)/.exec(src)[1];
    const b = await this.pixels(src.replace(/view=checker-[a-z]+/, "view=" + view));
    const c = await this.pixels(src);
    let wrong = 0, differ = 0;
    for (let y = 0; y < c.height; y++) {
      for (let x = 0; x < c.width; x++) {
        const p = 4 * (y * c.width + x);
        const source = ((Math.floor(x / tile) + Math.floor(y / tile)) % 2) ? b : a;
        let same = true, abDiffer = false;
        for (let k = 0; k < 3; k++) {
          same = same && c.data[p + k] === source.data[p + k];
          abDiffer = abDiffer || a.data[p + k] !== b.data[p + k];
        }
        wrong += same ? 0 : 1;
        differ += abDiffer ? 1 : 0;
      }
    }
    return {pixels: c.width * c.height, wrong: wrong, differ: differ};
  },
  async colourCentroid(src, rgb) {
    const d = await this.pixels(src);
    let n = 0, sx = 0, sy = 0;
    for (let y = 0; y < d.height; y++) {
      for (let x = 0; x < d.width; x++) {
        const p = 4 * (y * d.width + x);
        if (d.data[p] === rgb[0] && d.data[p + 1] === rgb[1] && d.data[p + 2] === rgb[2]) {
          n++; sx += x; sy += y;
        }
      }
    }
    return {count: n, x: n ? sx / n : null, y: n ? sy / n : null};
  },
  imagesReady() {
    const images = [...document.querySelectorAll("#images img")];
    return images.length > 0 && images.every(i => i.complete && i.naturalWidth > 0);
  },
  sources() {
    return [...document.querySelectorAll("#images img")].map(i => i.src);
  },
  set(id, value, event) {
    const e = document.getElementById(id);
    e.value = value;
    e.dispatchEvent(new Event(event || "change"));
  },
  async sliceChange(to) {
    const start = performance.now();
    this.set("slice", to, "input");
    while (!this.imagesReady()) {
      await new Promise(r => setTimeout(r, 2));
    }
    return performance.now() - start;
  },
};
true
"""

PANELS = ["rigid", "deformed", "correction", "field", "jacobian", "structures"]


def js(value):
    return json.dumps(value)


def contour_planes(api, rtstruct, name):
    """{z: (mean x, mean y)} of a structure's contours in the RTSTRUCT (LPS mm). Orthanc's tags
    leave long values out, so each Contour Data is read through /content."""
    tags = api.get("/instances/%s/tags?simplify" % rtstruct)
    number = [r["ROINumber"] for r in tags["StructureSetROISequence"] if r["ROIName"] == name][0]
    planes = {}
    for r, roi in enumerate(tags["ROIContourSequence"]):
        if roi["ReferencedROINumber"] != number:
            continue
        for c in range(len(roi.get("ContourSequence") or [])):
            status, data = api.request("GET", "/instances/%s/content/3006-0039/%d/3006-0040/%d/3006-0050"
                                       % (rtstruct, r, c))
            values = [float(v) for v in data.decode().strip("\x00 ").split("\\")]
            xs, ys, zs = values[0::3], values[1::3], values[2::3]
            planes[round(zs[0], 3)] = (sum(xs) / len(xs), sum(ys) / len(ys))
    return planes


def cbct_geometry(api, series):
    """(slice z positions in the reader's order, x0, y0, column spacing, row spacing); axial images only."""
    positions = []
    first = None
    for instance in api.get("/series/%s" % series)["Instances"]:
        tags = api.get("/instances/%s/tags?simplify" % instance)
        position = [float(v) for v in tags["ImagePositionPatient"].split("\\")]
        positions.append(position)
        first = first or tags
    orientation = [float(v) for v in first["ImageOrientationPatient"].split("\\")]
    if max(abs(a - b) for a, b in zip(orientation, [1, 0, 0, 0, 1, 0])) > 1e-3:
        return None
    positions.sort(key=lambda p: p[2])
    spacing = [float(v) for v in first["PixelSpacing"].split("\\")]
    return [p[2] for p in positions], positions[0][0], positions[0][1], spacing[1], spacing[0]


def wait_images(browser):
    browser.wait_for("window.__disc.imagesReady()", 60, "the review images")


def check_views(api, browser, shots):
    for panel in PANELS:
        modes = ["checker", "blend", "diff"] if panel in ("rigid", "deformed") else [None]
        for mode in modes:
            browser.evaluate("window.__disc.set('panel', %s)" % js(panel))
            if mode:
                browser.evaluate("window.__disc.set('compare', %s)" % js(mode))
            wait_images(browser)
            for src in browser.evaluate("window.__disc.sources()"):
                s = browser.evaluate("window.__disc.stats(%s)" % js(src))
                view = src.split("view=")[1].split("&")[0]
                api.check(s["width"] > 0 and s["std"] > 5 and s["colours"] > 8,
                          "view %s renders (%dx%d, mean %.0f, std %.1f, %d colours)"
                          % (view, s["width"], s["height"], s["mean"], s["std"], s["colours"]))
            browser.screenshot(os.path.join(shots, "%s%s.png" % (panel, "-" + mode if mode else "")))


def check_checkerboard(api, browser):
    for panel in ("rigid", "deformed"):
        browser.evaluate("window.__disc.set('panel', %s); window.__disc.set('compare', 'checker'); "
                         "window.__disc.set('tile', 8)" % js(panel))
        wait_images(browser)
        src = browser.evaluate("window.__disc.sources()")[0]
        r = browser.evaluate("window.__disc.checker(%s, 8)" % js(src))
        api.check(r["wrong"] == 0 and r["differ"] > 0.05 * r["pixels"],
                  "%s checkerboard alternates CBCT and CT tiles of 8 px (%d of %d pixels off, the sources "
                  "differ at %d)" % (panel, r["wrong"], r["pixels"], r["differ"]))


def check_structures(api, browser, content, info):
    geometry = cbct_geometry(api, content["CBCT"])
    if not api.check(geometry is not None, "the CBCT is axial (contour positions can be checked)"):
        return
    zs, x0, y0, dx, dy = geometry
    sphere = [s for s in info["CBCTStructures"] if s["Name"] == "Sphere"][0]
    planes = contour_planes(api, content["RTSTRUCT"], "Sphere")
    browser.evaluate("window.__disc.set('panel', 'structures'); window.__disc.set('plane', 'axial')")
    # The slice nearest the middle of the propagated sphere.
    middle = sorted(planes)[len(planes) // 2]
    k = min(range(len(zs)), key=lambda n: abs(zs[n] - middle))
    browser.evaluate("window.__disc.set('slice', %d, 'input')" % k)
    wait_images(browser)
    sources = browser.evaluate("window.__disc.sources()")
    on_cbct = [s for s in sources if "view=cbct-structures" in s][0]
    found = browser.evaluate("window.__disc.colourCentroid(%s, %s)" % (js(on_cbct), js(sphere["Colour"])))
    expected = planes[min(planes, key=lambda z: abs(z - zs[k]))]
    ex, ey = (expected[0] - x0) / dx, (expected[1] - y0) / dy
    api.check(found["count"] > 10 and abs(found["x"] - ex) < 2 and abs(found["y"] - ey) < 2,
              "the Sphere's colour outlines it on CBCT slice %d: %d pixels about (%.1f, %.1f), the RTSTRUCT's "
              "contour about (%.1f, %.1f)" % (k, found["count"], found["x"] or -1, found["y"] or -1, ex, ey))
    on_ct = [s for s in sources if "view=ct-structures" in s][0]
    ct_found = browser.evaluate("window.__disc.colourCentroid(%s, %s)" % (js(on_ct), js(sphere["Colour"])))
    api.check(ct_found["count"] > 10, "the Sphere's colour is on the CT too (%d pixels)" % ct_found["count"])
    outside = [n for n in range(len(zs)) if min(abs(zs[n] - z) for z in planes) > 1.5 * abs(zs[1] - zs[0])]
    if outside:
        browser.evaluate("window.__disc.set('slice', %d, 'input')" % outside[0])
        wait_images(browser)
        src = [s for s in browser.evaluate("window.__disc.sources()") if "view=cbct-structures" in s][0]
        none = browser.evaluate("window.__disc.colourCentroid(%s, %s)" % (js(src), js(sphere["Colour"])))
        api.check(none["count"] == 0, "no Sphere colour on CBCT slice %d, beyond its contours" % outside[0])


def check_ct_follows_by_position(api, browser, content, info):
    """The CT's slice is the one at the CBCT slice's patient position (not the same fraction)."""
    cbct, ct = cbct_geometry(api, content["CBCT"]), cbct_geometry(api, content["CT"])
    if not api.check(cbct is not None and ct is not None, "CT and CBCT are axial (slice positions can be compared)"):
        return
    cbct_z, ct_z = cbct[0], ct[0]
    table = info["CTSliceOfCBCTSlice"]["axial"]
    nearest = [min(range(len(ct_z)), key=lambda n: abs(ct_z[n] - z)) for z in cbct_z]
    api.check(table == nearest, "each CBCT slice's CT slice is the CT slice nearest its z (CBCT z %.1f..%.1f, "
              "CT z %.1f..%.1f; CBCT slice 0 -> CT slice %d)" % (cbct_z[0], cbct_z[-1], ct_z[0], ct_z[-1], table[0]))
    browser.evaluate("window.__disc.set('panel', 'structures'); window.__disc.set('plane', 'axial'); "
                     "window.__disc.set('slice', 1, 'input')")
    wait_images(browser)
    src = [s for s in browser.evaluate("window.__disc.sources()") if "view=ct-structures" in s][0]
    api.check("index=%d&" % table[1] in src, "the page shows CT slice %d with CBCT slice 1 (%s)"
              % (table[1], src.split("?")[1]))


def check_metrics_table(api, browser, content):
    """NMI and edge RMSE before / after in the table; stages in the order they ran; a small log."""
    rows = browser.evaluate("[...document.querySelectorAll('#metrics tbody tr')].map(r => "
                            "[r.querySelector('th').textContent, r.querySelector('td').textContent])")
    shown = dict(rows)
    similarity = content["Metrics"].get("Similarity", {})
    for key, label in (("NMI", "NMI with the CBCT"), ("EdgeRMSE", "Edge RMSE with the CBCT")):
        values = [similarity.get(stage, {}).get(key) for stage in ("Rigid", "Deformed")]
        row = [text for name, text in rows if name.startswith(label)]
        api.check(all(isinstance(v, float) and 0 <= v <= 1 for v in values) and row
                  and row[0] == "%.3f \u2192 %.3f" % tuple(values),
                  "%s before -> after: job %s, table %s" % (key, values, row))
    engine_order = ["download", "decode", "rigid", "resample", "deformable", "propagation", "encode", "upload"]
    stages = [name[len("Seconds: "):] for name, _ in rows if name.startswith("Seconds: ") and name != "Seconds in all"]
    api.check(stages == [s for s in engine_order if s in content["Stages"]] and len(stages) >= 6,
              "the stages are listed in the order they ran: %s" % stages)
    log = content["Metrics"]["Convergence"]
    per_level = {level: log["Level"].count(level) for level in set(log["Level"])}
    api.check(len(per_level) == len(content["Metrics"]["Deformable"]["IterationsPerLevel"])
              and max(per_level.values()) <= 50 and "Seconds: deformable" in shown,
              "the convergence log has every level, at most 50 points each (%s)" % per_level)


def check_scrolling(api, browser):
    browser.evaluate("window.__disc.set('panel', 'correction'); window.__disc.set('slice', 2, 'input')")
    wait_images(browser)
    before = browser.evaluate("window.__disc.sources()")[0]
    stats_before = browser.evaluate("window.__disc.stats(%s)" % js(before))
    browser.evaluate("document.getElementById('images').dispatchEvent(new WheelEvent('wheel', "
                     "{deltaY: 100, bubbles: true, cancelable: true}))")
    wait_images(browser)
    after = browser.evaluate("window.__disc.sources()")[0]
    slider = browser.evaluate("Number(document.getElementById('slice').value)")
    stats_after = browser.evaluate("window.__disc.stats(%s)" % js(after))
    api.check(slider == 3 and "index=3" in after and stats_after["mean"] != stats_before["mean"],
              "the mouse wheel moves to slice 3 and the image changes (mean %.2f -> %.2f)"
              % (stats_before["mean"], stats_after["mean"]))
    # Slice-change time in the browser on this small case (printed, not asserted); a new level
    # each time, so that no image comes from the browser's cache.
    times = [browser.evaluate("review.level = %d; window.__disc.sliceChange(%d)" % (41 + n, n % 5)) for n in range(10)]
    print("  info  slice change with 3 images (request, render, PNG, decode): median %.0f ms, max %.0f ms"
          % (statistics.median(times), max(times)))


def check_decision(api, browser, content, shots):
    registration = content["Registration"]
    status, answer = api.request("POST", "/disc/review/%s/decision" % registration, {"Decision": "rejected"})
    api.check(status == 400 and "Comment" in answer.get("Message", ""), "a rejection without a comment is refused")
    comment = "Field folds near the <b>block</b> & \"sphere\""
    browser.evaluate("document.querySelector('#decision [value=rejected]').checked = true; "
                     "document.querySelector('#decision textarea').value = %s; "
                     "document.getElementById('decision').requestSubmit(); true" % js(comment))
    browser.wait_for("document.getElementById('decision-answer').textContent === 'recorded'", 30, "the decision")
    status, stored = api.request("GET", "/instances/%s/metadata/1024" % registration)
    api.check(status == 200 and isinstance(stored, dict) and stored.get("Decision") == "rejected"
              and stored.get("Comment") == comment and stored.get("Time"),
              "the decision is stored in the REG's metadata 1024: %s" % (stored,))
    review = api.get("/disc/review/%s" % registration)
    api.check(review["Decision"] == stored, "GET /disc/review/{id} reads it back")
    listed = [r for r in api.get("/disc/review") if r["Registration"] == registration][0]
    api.check(listed["Decision"] == stored, "the list carries the decision")
    browser.navigate(api.BASE + "/disc/app?registration=" + registration)
    browser.wait_for("document.readyState === 'complete' && "
                     "document.querySelector('#registrations tbody tr.rejected') !== null && "
                     "document.getElementById('review').classList.contains('rejected')", 30, "the rejected marks")
    badge = browser.evaluate("document.querySelector('#registrations tbody tr.rejected .badge').textContent")
    shown = browser.evaluate("document.getElementById('decision-now').textContent")
    api.check(badge == "REJECTED" and comment in shown, "the page marks the registration rejected, comment as text")
    browser.evaluate(HELPERS)
    wait_images(browser)
    browser.screenshot(os.path.join(shots, "rejected.png"))


def check_text_and_headers(api, browser):
    name = browser.evaluate("document.querySelector('#registrations tbody td').textContent")
    scripts = browser.evaluate("document.querySelectorAll('#registrations script, #review script, "
                               "#register script').length")
    title = browser.evaluate("document.getElementById('review-title').textContent")
    api.check("<script>x</script>" in name and "&" in name and '"Q"' in name and scripts == 0
              and "<script>" in title, "the patient name %r shows as text, no markup made of it" % name)
    with urllib.request.urlopen(api.BASE + "/disc/app", timeout=30) as answer:
        headers = answer.headers
    api.check("script-src 'self'" in headers.get("Content-Security-Policy", "")
              and headers.get("X-Frame-Options") == "DENY" and headers.get("X-Content-Type-Options") == "nosniff",
              "the page is served with Content-Security-Policy, X-Frame-Options and nosniff")


def check_series_link(api, browser, content):
    """Orthanc Explorer's target opens the series' latest registration; unknown series: a message."""
    browser.navigate(api.BASE + "/disc/app?series=" + content["CBCT"])
    browser.wait_for("document.readyState === 'complete' && document.getElementById('review').hidden === false && "
                     "document.querySelectorAll('#images img').length > 0", 60, "the review of the series")
    latest = sorted(api.get("/series/%s/disc" % content["CBCT"]), key=lambda r: r["Time"])[-1]
    opened = browser.evaluate("decodeURIComponent(document.querySelector('#images img').src)")
    api.check("/disc/review/%s/slice" % latest["Registration"] in opened, "?series= opens its latest registration")
    errors_before = list(browser.errors)
    browser.navigate(api.BASE + "/disc/app?series=no-such-series")
    browser.wait_for("document.readyState === 'complete' && "
                     "document.getElementById('message').textContent.includes('Unknown series')", 30,
                     "the unknown-series message")
    api.check(True, "?series=<unknown> shows 'Unknown series'")
    return errors_before


def test_review_station(api, content):
    print("Review station in headless Chromium")
    shots = os.path.join(api.BUILD, "review-screenshots")
    os.makedirs(shots, exist_ok=True)
    browser = devtools.Browser()
    try:
        started = time.time()
        browser.navigate(api.BASE + "/disc/app?registration=" + content["Registration"])
        browser.wait_for("document.readyState === 'complete'", 30, "the page")
        browser.evaluate(HELPERS)
        wait_images(browser)
        print("  info  first review (download, decode, resample) and its images: %.1f s" % (time.time() - started))
        info = api.get("/disc/review/%s" % content["Registration"])
        check_views(api, browser, shots)
        check_checkerboard(api, browser)
        check_structures(api, browser, content, info)
        check_ct_follows_by_position(api, browser, content, info)
        check_metrics_table(api, browser, content)
        check_scrolling(api, browser)
        check_text_and_headers(api, browser)
        check_decision(api, browser, content, shots)
        errors = check_series_link(api, browser, content)
        api.check(not errors, "no console errors or exceptions on the page %s" % errors[:3])
        print("  info  screenshots in %s" % shots)
    finally:
        browser.close()
