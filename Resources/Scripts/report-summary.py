#!/usr/bin/python3
"""Condenses disc-report's report.json files into the Markdown tables of TestBed/results/:
per case and method the field error in the body, min det J, mean Dice and seconds; the image
metrics; the error per tissue region; DISC's mask census and levels; the truth = identity runs;
the real case's Dice. Usage: report-summary.py REPORT_DIR [LABEL=REPORT_DIR ...]"""
import json
import sys


def number(v, digits=2):
    return "n/a" if v is None else f"{v:.{digits}f}"


def mean_dice(result):
    values = [s["dice"] for s in result.get("structures", []) if s.get("dice") is not None]
    return sum(values) / len(values) if values else None


def seconds_of(case):
    return {r["method"]: r["seconds"] for r in case.get("runs", [])}


def case_table(case):
    seconds = seconds_of(case)
    lines = ["| method | mean (mm) | p95 (mm) | min det J | mean Dice | s |", "|---|---|---|---|---|---|"]
    for r in case["results"]:
        e = r["fieldErrorBody"]
        name = r["method"]
        lines.append(f"| {name} | {number(e['meanMm'])} | {number(e['p95Mm'])} | "
                     f"{number(r['jacobianBodyInFov']['min'], 3)} | {number(mean_dice(r), 3)} | "
                     f"{number(seconds.get(name), 0)} |")
    return lines


def pairs_table(pairs):
    lines = ["| images | NMI | FSIM | edge RMSE |", "|---|---|---|---|"]
    for p in pairs:
        lines.append(f"| {p['pair']} | {number(p['nmi'], 4)} | {number(p['fsimMean'], 4)} | "
                     f"{number(p['cannyEdgeRmse'], 4)} |")
    return lines


def tissue_table(diagnostics):
    regions = diagnostics.get("regions", [])
    if not regions:
        return []
    methods = list(regions[0]["fieldError"].keys())
    lines = ["| region | voxels | " + " | ".join(methods) + " |", "|---|---|" + "---|" * len(methods)]
    for r in regions:
        cells = [number(r["fieldError"][m]["mean"]) for m in methods]
        lines.append(f"| {r['region']} | {r['voxels']} | " + " | ".join(cells) + " |")
    return lines


def census_table(diagnostics):
    lines = ["| region | masked | degenerate | only HU | only a | both |", "|---|---|---|---|---|---|"]
    for m in diagnostics.get("mask", []):
        valid = max(m["valid"], 1)
        both = m["masked"] - m["degenerate"] - m["onlyHuDifference"] - m["onlyAOutOfRange"]
        share = [100.0 * x / valid for x in (m["masked"], m["degenerate"], m["onlyHuDifference"],
                                              m["onlyAOutOfRange"], both)]
        lines.append(f"| {m['region']} | " + " | ".join(f"{s:.1f} %" for s in share) + " |")
    levels = ", ".join(f"level {l['level']}: {l['iterations']} it., masked {100 * l['firstMaskedFraction']:.1f} -> "
                       f"{100 * l['lastMaskedFraction']:.1f} %" for l in diagnostics.get("levels", []))
    return lines + ["", f"dHU {number(diagnostics.get('deltaHU'), 1)}, HU0 {number(diagnostics.get('hu0'), 1)}, "
                        f"median(a) {number(diagnostics.get('medianA'), 3)}; {levels}."]


def identity_lines(diagnostics):
    out = []
    for i in diagnostics.get("identity", []):
        out.append(f"- truth = identity, {i['method']}: moves {number(i['motion']['mean'])} mm mean "
                   f"(p95 {number(i['motion']['p95'])}), deformable part {number(i['deformable']['mean'])} mm, "
                   f"rigid {number(i['rigidMm'])} mm / {number(i['rigidDegrees'], 3)} deg")
    return out


def real_table(real):
    lines = ["| structure | delivered | rigid only | demons | DISC |", "|---|---|---|---|---|"]
    for s in real.get("structures", []):
        d = s["dice"]
        lines.append(f"| {s['cbctName']} | {number(d.get('delivered'), 3)} | {number(d.get('rigidOnly'), 3)} | "
                     f"{number(d.get('demons'), 3)} | {number(d.get('DISC'), 3)} |")
    return lines


def summarise(label, folder):
    with open(f"{folder}/report.json") as f:
        report = json.load(f)
    out = [f"## {label}", "", f"`{report['commandLine']}`", ""]
    for case in report.get("cases", []):
        out += [f"### {case['name']} ({case['source']})", ""] + case_table(case) + [""]
        out += pairs_table(case["pairs"]) + [""]
        d = case.get("diagnostics", {})
        out += tissue_table(d) + [""] + census_table(d) + [""] + identity_lines(d) + [""]
    if "realCase" in report:
        out += ["### real pancreas pair (Dice on the CBCT-drawn structures)", ""] + real_table(report["realCase"]) + [""]
    return out


def main():
    lines = []
    for argument in sys.argv[1:]:
        label, _, folder = argument.rpartition("=")
        lines += summarise(label or folder, folder)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
