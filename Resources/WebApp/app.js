// DISC review station (index.html). Every value from DICOM or the server reaches the page as
// text (textContent, never markup). Images are rendered by the plugin (GET
// /disc/review/{registration}/slice), so nothing here reads DICOM.
"use strict";
const root = "..";  // this page is /disc/app
const query = new URLSearchParams(window.location.search);

// Element factory: el("td", {className: "x"}, "text", child, ...).
function el(tag, properties, ...children) {
  const node = document.createElement(tag);
  Object.assign(node, properties || {});
  for (const child of children) {
    if (child !== null && child !== undefined) {
      node.append(child instanceof Node ? child : String(child));
    }
  }
  return node;
}

function link(href, label) {
  return el("a", { href: href }, label);
}

function showMessage(text) {
  const box = document.getElementById("message");
  box.replaceChildren(text ? el("span", { className: "error" }, text) : "");
}

async function getJson(path) {
  const answer = await fetch(root + path);
  if (!answer.ok) {
    let message = path + ": HTTP " + answer.status;
    try {
      message = (await answer.json()).Message || message;
    } catch (ignored) {
      // not JSON: keep the status
    }
    const error = new Error(message);
    error.status = answer.status;
    throw error;
  }
  return answer.json();
}

function dicomDate(date, time) {
  if (!date || date.length !== 8) {
    return date || "";
  }
  const t = time && time.length >= 4 ? " " + time.substring(0, 2) + ":" + time.substring(2, 4) : "";
  return date.substring(0, 4) + "-" + date.substring(4, 6) + "-" + date.substring(6, 8) + t;
}

function dicomName(name) {
  return (name || "").split("^").filter(part => part !== "").join(" ");
}

function decisionBadge(decision) {
  if (!decision) {
    return el("span", {}, "not reviewed");
  }
  const label = decision.Decision === "rejected" ? "REJECTED" : "approved";
  const who = (decision.User ? " by " + decision.User : "") + " " + decision.Time;
  return el("span", { title: decision.Comment || "" }, el("span", { className: "badge " + decision.Decision }, label), who);
}

// ---------------------------------------------------------------------------------------------
// The list: registrations, jobs and the status line.

let registrations = [];

async function refreshStatus() {
  const s = await getJson("/disc/status");
  document.getElementById("status").textContent =
    "Version " + s.Version + " \u00b7 device " + s.Device.Effective +
    (s.Device.CudaAvailable ? "" : " (" + s.Device.Reason + ")") +
    " \u00b7 automatic processing " + (s.AutomaticProcessing ? "on" : "off") +
    " \u00b7 queue: " + s.Queue.Pending + " pending, " + s.Queue.WaitingForSlot + " waiting, " +
    s.Queue.Running + " running";
}

function registrationRow(r) {
  const open = el("button", { type: "button" }, "Review");
  open.addEventListener("click", () => openReview(r.Registration));
  const row = el("tr", { className: r.Decision && r.Decision.Decision === "rejected" ? "rejected" : "" },
    el("td", {}, dicomName(r.PatientName)), el("td", {}, r.PatientID),
    el("td", {}, dicomDate(r.CBCTDate, r.CBCTTime)), el("td", {}, r.CBCTDescription),
    el("td", {}, r.CTDescription),
    el("td", {}, r.State === "superseded" ? "superseded (the CBCT grew)" : "done"), el("td", {}, decisionBadge(r.Decision)),
    el("td", {}, Number(r.Seconds).toFixed(1)), el("td", {}, open));
  row.dataset.registration = r.Registration;
  return row;
}

async function refreshRegistrations() {
  registrations = await getJson("/disc/review");
  const series = query.get("series");
  const shown = series ? registrations.filter(r => r.CBCT === series || r.CT === series) : registrations;
  document.getElementById("filter").textContent = series ? "of the selected series (" + shown.length + ")" : "";
  document.querySelector("#registrations tbody").replaceChildren(...shown.map(registrationRow));
}

async function refreshJobs() {
  const jobs = (await getJson("/jobs?expand")).filter(j => j.Type === "DISC");
  const rows = jobs.map(j => {
    const c = j.Content || {};
    const active = j.State === "Running" || j.State === "Pending";
    const bar = el("div");
    bar.style.width = Number(j.Progress) + "%";
    let cancel = null;
    if (active) {
      cancel = el("button", { type: "button" }, "Cancel");
      cancel.addEventListener("click", async () => {
        await fetch(root + "/jobs/" + encodeURIComponent(j.ID) + "/cancel", { method: "POST", body: "" });
        refresh();
      });
    }
    return el("tr", {}, el("td", {}, link(root + "/jobs/" + encodeURIComponent(j.ID), j.ID.substring(0, 8))),
      el("td", { className: j.State === "Failure" ? "error" : "" }, j.State),
      el("td", {}, el("span", { className: "bar" }, bar), " " + j.Progress + "%"),
      el("td", { className: c.Error ? "error" : "" }, c.Error || c.Stage || ""),
      el("td", {}, (c.CBCT || "").substring(0, 8)), el("td", {}, cancel));
  });
  document.querySelector("#jobs tbody").replaceChildren(...rows);
}

async function refresh() {
  try {
    await Promise.all([refreshStatus(), refreshRegistrations(), refreshJobs()]);
  } catch (error) {
    showMessage(error.message);
  }
}

// ---------------------------------------------------------------------------------------------
// Starting a registration: the patient, then its series and structure sets from lists.

function option(value, label) {
  return el("option", { value: value }, label);
}

async function fillPatients() {
  const form = document.getElementById("register");
  const patients = await getJson("/patients?expand");
  form.Patient.replaceChildren(option("", "choose a patient"), ...patients.map(p =>
    option(p.ID, dicomName(p.MainDicomTags.PatientName) + " (" + p.MainDicomTags.PatientID + ")")));
}

async function fillSeries(patient) {
  const form = document.getElementById("register");
  const series = patient ? await getJson("/patients/" + encodeURIComponent(patient) + "/series") : [];
  const label = s => dicomDate(s.MainDicomTags.SeriesDate, s.MainDicomTags.SeriesTime) + " " +
    (s.MainDicomTags.SeriesDescription || "(no description)") + " \u00b7 " + s.Instances.length + " images";
  const images = series.filter(s => s.MainDicomTags.Modality === "CT");
  form.CT.replaceChildren(...images.map(s => option(s.ID, label(s))));
  form.CBCT.replaceChildren(...images.map(s => option(s.ID, label(s))));
  if (images.length > 1) {
    form.CBCT.selectedIndex = images.length - 1;  // Orthanc lists older series first, mostly
  }
  const sets = series.filter(s => s.MainDicomTags.Modality === "RTSTRUCT");
  const structureSets = sets.flatMap(s => s.Instances.map(i => option(i, label(s))));
  form.RTSTRUCT.replaceChildren(option("auto", "the RTSTRUCT of the CT (automatic)"), option("none", "none"),
    ...structureSets);
}

document.getElementById("register").Patient.addEventListener("change", event => {
  fillSeries(event.target.value).catch(error => showMessage(error.message));
});

document.getElementById("register").addEventListener("submit", async event => {
  event.preventDefault();
  const form = event.target;
  const body = { CT: form.CT.value, CBCT: form.CBCT.value };
  if (form.RTSTRUCT.value === "none") {
    body.RTSTRUCT = null;
  } else if (form.RTSTRUCT.value !== "auto") {
    body.RTSTRUCT = form.RTSTRUCT.value;
  }
  const answer = await fetch(root + "/disc/register", { method: "POST", body: JSON.stringify(body) });
  const json = await answer.json();
  document.getElementById("answer").replaceChildren(answer.ok ? el("span", {}, "submitted as job " + json.ID)
    : el("span", { className: "error" }, json.Message));
  refresh();
});

// ---------------------------------------------------------------------------------------------
// The review of one registration.

const panels = {
  rigid: { compare: true, images: [["checker-rigid", "CBCT / CT after the rigid stage"]] },
  deformed: { compare: true, images: [["checker-deformed", "CBCT / deformed CT"]] },
  correction: { images: [["cbct", "CBCT"], ["corrected", "corrected CBCT"], ["diff-corrected", "corrected - CBCT (\u00b1300 HU)"]] },
  field: { images: [["field", "displacement over the CBCT"]] },
  jacobian: { images: [["jacobian", "det J: blue < 1 < red, magenta \u2264 0"]] },
  structures: { images: [["ct-structures", "CT with its structures"], ["cbct-structures", "CBCT with the propagated structures (yellow: field of view)"]] },
};

const review = { id: null, info: null, window: 400, level: 40, index: {} };

function control(id) {
  return document.getElementById(id);
}

function viewsOfPanel() {
  const panel = panels[control("panel").value];
  return panel.images.map(([view, caption]) => {
    const name = panel.compare ? view.replace("checker", control("compare").value) : view;
    return [name, caption];
  });
}

function gridOf(view) {
  return view.startsWith("ct") ? review.info.CTGrid : review.info.CBCTGrid;
}

// The CBCT slice index drives the CT's: the CT slice at the same patient position (the plugin's table).
function indexOn(view) {
  const index = Number(control("slice").value);
  return gridOf(view) === review.info.CTGrid ? review.info.CTSliceOfCBCTSlice[control("plane").value][index] : index;
}

function sliceUrl(view) {
  const p = new URLSearchParams({ view: view, plane: control("plane").value, index: indexOn(view),
    window: Math.round(review.window), level: Math.round(review.level), tile: control("tile").value,
    blend: control("blend").value / 100 });
  return root + "/disc/review/" + encodeURIComponent(review.id) + "/slice?" + p.toString();
}

function renderImages() {
  if (!review.info) {
    return;
  }
  const panel = panels[control("panel").value];
  control("compare-label").hidden = !panel.compare;
  control("tile-label").hidden = !(panel.compare && control("compare").value === "checker");
  control("blend-label").hidden = !(panel.compare && control("compare").value === "blend");
  control("window-text").textContent = "W " + Math.round(review.window) + " / L " + Math.round(review.level);
  const plane = control("plane").value;
  control("slice-number").textContent = control("slice").value + " / " + (review.info.CBCTGrid[plane].Slices - 1);
  const figures = viewsOfPanel().map(([view, caption]) => {
    const g = gridOf(view)[plane];
    const img = el("img", { alt: caption, src: sliceUrl(view) });
    img.dataset.view = view;
    // Square millimetres on screen: 512 px across, the height from the pixel sizes.
    const width = Math.min(512, Math.max(256, g.Width * 2));
    img.style.width = width + "px";
    img.style.height = Math.round(width * (g.Height * g.PixelHeightMm) / (g.Width * g.PixelWidthMm)) + "px";
    return el("figure", {}, img, el("figcaption", {}, caption));
  });
  control("images").replaceChildren(...figures);
  renderLegend();
}

function renderLegend() {
  const panelName = control("panel").value;
  const legend = control("legend");
  if (panelName === "structures") {
    const item = s => {
      const swatch = el("span", { className: "swatch" });
      swatch.style.background = "rgb(" + s.Colour.join(",") + ")";
      return el("span", {}, swatch, s.Name);
    };
    legend.replaceChildren("CT: ", ...review.info.CTStructures.map(item), el("br"), "CBCT: ",
      ...review.info.CBCTStructures.map(item));
  } else if (panelName === "field") {
    const scale = review.info.ArrowScale[control("plane").value];
    legend.replaceChildren("Colour: |u| from 0 (dark blue) to " + review.info.MaxDisplacementMm.toFixed(1) +
      " mm (red); arrows: the in-plane displacement every 16 pixels, drawn " + scale.toFixed(1) +
      " times its length.");
  } else {
    legend.replaceChildren();
  }
}

function setSliceRange() {
  const plane = control("plane").value;
  const count = review.info.CBCTGrid[plane].Slices;
  const slider = control("slice");
  slider.max = count - 1;
  slider.value = review.index[plane] !== undefined ? review.index[plane] : Math.floor(count / 2);
}

function renderDecision() {
  const d = review.info.Decision;
  control("review").classList.toggle("rejected", Boolean(d && d.Decision === "rejected"));
  control("decision-now").replaceChildren(decisionBadge(d), d && d.Comment ? el("div", {}, "Comment: " + d.Comment) : "");
}

function metricRow(name, value) {
  return el("tr", {}, el("th", {}, name), el("td", {}, value === null || value === undefined ? "-" : value));
}

function fixed(value, digits) {
  return typeof value === "number" ? value.toFixed(digits) : "-";
}

// "before -> after" of a similarity score (Metrics.Similarity: the CT after the rigid stage and the
// deformed CT, each against the CBCT); "-" for registrations made before it was measured.
function beforeAfter(similarity, key, digits) {
  return similarity ? fixed(similarity.Rigid[key], digits) + " \u2192 " + fixed(similarity.Deformed[key], digits) : "-";
}

function renderMetrics() {
  const record = review.info.Record;
  const m = record.Metrics || {};
  const rigid = m.Rigid || {};
  const deformable = m.Deformable || {};
  const rows = [
    metricRow("Rigid translation (mm)", (rigid.TranslationMm || []).map(t => t.toFixed(2)).join(", ")),
    metricRow("Rigid rotation (degrees)", fixed(rigid.RotationDegrees, 2)),
    metricRow("\u0394HU (global shift of the CBCT)", fixed(deformable.DeltaHU, 1)),
    metricRow("Iterations per level, full resolution first", (deformable.IterationsPerLevel || []).join(", ")),
    metricRow("NMI with the CBCT (valid region): rigid \u2192 deformed CT", beforeAfter(m.Similarity, "NMI", 3)),
    metricRow("Edge RMSE with the CBCT (Canny, valid region): rigid \u2192 deformed CT",
      beforeAfter(m.Similarity, "EdgeRMSE", 3)),
    metricRow("Largest displacement in the field of view (mm)", fixed(review.info.MaxDisplacementMm, 2)),
    metricRow("min det J (REG grid, field of view)", fixed(review.info.MinJacobian, 3)),
    metricRow("Share with det J \u2264 0", fixed(review.info.ShareFolded * 100, 3) + " %"),
  ];
  const onCbct = new Map(review.info.CBCTStructures.map(s => [s.Name, s.VolumeCc]));
  for (const s of review.info.CTStructures) {
    rows.push(metricRow("Volume of " + s.Name + " (cc): CT / CBCT", s.VolumeCc.toFixed(1) + " / " +
      (onCbct.has(s.Name) ? onCbct.get(s.Name).toFixed(1) : "-")));
  }
  const stages = record.Stages || {};
  for (const stage of review.info.StageOrder.filter(name => name in stages)) {
    rows.push(metricRow("Seconds: " + stage, stages[stage].toFixed(2)));
  }
  rows.push(metricRow("Seconds in all", fixed(record.Seconds, 1)), metricRow("Device", record.Device),
    metricRow("Node", record.Node || "-"));
  control("metrics").tBodies[0].replaceChildren(...rows);
}

// Three stacked plots sharing the iteration axis (all levels in order, a line between levels):
// l(k), mean a and mean b. A long level's log keeps some of its iterations ("Iteration" says
// which), so points are placed by iteration, each level after the iterations of those before.
function renderConvergence() {
  const canvas = control("convergence");
  const c = canvas.getContext("2d");
  c.clearRect(0, 0, canvas.width, canvas.height);
  const log = (review.info.Record.Metrics || {}).Convergence;
  if (!log || !log.L.length) {
    c.fillText("No convergence log was kept for this registration.", 10, 20);
    return;
  }
  const position = [];
  let before = 0;
  log.Level.forEach((level, i) => {
    if (i > 0 && level !== log.Level[i - 1]) {
      before += log.Iteration[i - 1];
    }
    position.push(before + log.Iteration[i]);
  });
  const n = position[position.length - 1];
  const series = [["l(k)", log.L, "#c33"], ["mean a", log.MeanA, "#36c"], ["mean b (HU)", log.MeanB, "#393"]];
  const left = 70, right = canvas.width - 10, band = (canvas.height - 20) / series.length;
  const x = i => left + (right - left) * (n <= 1 ? 0.5 : (position[i] - 1) / (n - 1));
  c.font = "11px sans-serif";
  series.forEach(([name, values, colour], s) => {
    const top = 5 + s * band, bottom = top + band - 15;
    const finite = values.filter(v => v !== null && isFinite(v));
    c.fillStyle = "#333";
    c.fillText(name, 4, top + 12);
    c.strokeStyle = "#ccc";
    c.strokeRect(left, top, right - left, bottom - top);
    if (!finite.length) {
      c.fillText("not defined (demons)", left + 8, top + 16);
      return;
    }
    const lo = Math.min(...finite), hi = Math.max(...finite), span = hi > lo ? hi - lo : 1;
    const y = v => bottom - (bottom - top) * (v - lo) / span;
    c.fillText(hi.toPrecision(3), 4, top + 26);
    c.fillText(lo.toPrecision(3), 4, bottom);
    c.strokeStyle = "#999";
    for (let i = 1; i < position.length; i++) {
      if (log.Level[i] !== log.Level[i - 1]) {
        c.beginPath();
        c.moveTo(x(i), top);
        c.lineTo(x(i), bottom);
        c.stroke();
      }
    }
    c.strokeStyle = colour;
    c.beginPath();
    let drawing = false;
    values.forEach((v, i) => {
      if (v === null || !isFinite(v)) {
        drawing = false;
        return;
      }
      if (drawing) {
        c.lineTo(x(i), y(v));
      } else {
        c.moveTo(x(i), y(v));
      }
      drawing = true;
    });
    c.stroke();
  });
  c.fillStyle = "#333";
  c.fillText("iterations, coarse level first (" + n + " in all)", left, canvas.height - 4);
}

async function openReview(id) {
  review.id = id;
  review.info = null;
  control("review").hidden = false;
  control("review-title").textContent = "Review: loading the registration's images...";
  control("decision-answer").textContent = "";
  try {
    review.info = await getJson("/disc/review/" + encodeURIComponent(id));
  } catch (error) {
    control("review").hidden = true;
    showMessage("The review cannot be shown: " + error.message);
    return;
  }
  const r = registrations.find(x => x.Registration === id) || {};
  control("review-title").textContent = "Review: " + dicomName(r.PatientName) + " (" + (r.PatientID || "") + ") \u00b7 CBCT " +
    dicomDate(r.CBCTDate, r.CBCTTime) + " " + (r.CBCTDescription || "") + " \u00b7 CT " + (r.CTDescription || "");
  setSliceRange();
  renderDecision();
  renderMetrics();
  renderConvergence();
  renderImages();
}

for (const id of ["panel", "compare", "plane", "tile"]) {
  control(id).addEventListener("change", () => {
    if (id === "plane") {
      setSliceRange();
    }
    renderImages();
  });
}
for (const id of ["slice", "blend"]) {
  control(id).addEventListener("input", () => {
    review.index[control("plane").value] = Number(control("slice").value);
    renderImages();
  });
}
for (const button of document.querySelectorAll("[data-window]")) {
  button.addEventListener("click", () => {
    review.window = Number(button.dataset.window);
    review.level = Number(button.dataset.level);
    renderImages();
  });
}

// Scroll over an image: one slice per wheel notch.
control("images").addEventListener("wheel", event => {
  if (!review.info) {
    return;
  }
  event.preventDefault();
  const slider = control("slice");
  const next = Math.min(Number(slider.max), Math.max(0, Number(slider.value) + (event.deltaY > 0 ? 1 : -1)));
  if (next !== Number(slider.value)) {
    slider.value = next;
    slider.dispatchEvent(new Event("input"));
  }
}, { passive: false });

// Drag: right widens the window, down raises the level; the images follow on release.
let drag = null;
control("images").addEventListener("mousedown", event => {
  drag = { x: event.clientX, y: event.clientY, window: review.window, level: review.level };
  event.preventDefault();
});
window.addEventListener("mousemove", event => {
  if (drag) {
    review.window = Math.max(1, drag.window + 4 * (event.clientX - drag.x));
    review.level = drag.level + 4 * (event.clientY - drag.y);
    control("window-text").textContent = "W " + Math.round(review.window) + " / L " + Math.round(review.level);
  }
});
window.addEventListener("mouseup", () => {
  if (drag) {
    drag = null;
    renderImages();
  }
});

control("decision").addEventListener("submit", async event => {
  event.preventDefault();
  const form = event.target;
  const body = { Decision: form.Decision.value, Comment: form.Comment.value };
  const answer = await fetch(root + "/disc/review/" + encodeURIComponent(review.id) + "/decision",
    { method: "POST", body: JSON.stringify(body) });
  const json = await answer.json();
  if (answer.ok) {
    review.info.Decision = json;
    renderDecision();
    control("decision-answer").textContent = "recorded";
    refresh();
  } else {
    control("decision-answer").replaceChildren(el("span", { className: "error" }, json.Message));
  }
});

// ?registration=<REG instance> opens its review; ?series=<CBCT series> (Orthanc Explorer's button)
// opens the latest registration of that series, the others listed below.
async function start() {
  await refresh();
  fillPatients().catch(error => showMessage(error.message));
  const series = query.get("series");
  const registration = query.get("registration");
  if (registration) {
    openReview(registration);
  } else if (series) {
    try {
      const list = await getJson("/series/" + encodeURIComponent(series) + "/disc");
      const own = list.filter(r => r.CBCT === series || r.CorrectedCBCT === series || r.CT === series);
      own.sort((a, b) => (a.Time < b.Time ? 1 : -1));
      if (own.length === 0) {
        showMessage("Series " + series + " has no registration yet: start one below.");
      } else {
        openReview(own[0].Registration);
      }
    } catch (error) {
      showMessage(error.status === 404 ? "Unknown series: " + series : error.message);
    }
  }
  setInterval(refresh, 5000);
}

start();
