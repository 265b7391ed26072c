#!/usr/bin/env python3
"""The figures the docs quote, regenerated from the committed benchmark programs.

A quoted figure is marked in the Markdown as

    <!--fig:ID-->21 of 26<!--/fig-->

(the comments do not render). Each ID is defined below: the program that produces it
(a benchmark of benchmarks/, on committed queries and seeds, so the figure does not
depend on the machine) and how its output is written as text.

Usage:
    scripts/doc-figures.py check BUILD_DIR   # exit 1, naming each figure that differs
    scripts/doc-figures.py write BUILD_DIR   # rewrite the marked figures in place
    scripts/doc-figures.py list              # the IDs and the files that quote them

`check` also fails on a marker with an unknown ID, on an ID no doc quotes, and on a
marker left open. Standard library only."""

import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = ["README.md", "BENCHMARKS.md"] + sorted(
    os.path.join("docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
MARK = re.compile(r"<!--fig:([a-z0-9_.]+)-->(.*?)<!--/fig-->", re.S)
OPEN = re.compile(r"<!--fig:([a-z0-9_.]+)-->")


def jsonl(build, program, *args):
    """The records a benchmark prints, one JSON object a line."""
    exe = os.path.join(build, "benchmarks", program)
    if not os.access(exe, os.X_OK):
        raise SystemExit(f"doc-figures: {exe} is not built (configure with -DVAM_BUILD_BENCHMARKS=ON)")
    out = subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def percent(x):
    return f"{round(100 * x):d} %"


def times(x):
    return f"{x:.1f}×"


def dynamics_figures(build):
    """docs/dynamics.md, "Figures": vam-dynamics-figures at 360 deg/s and 3600 deg/s^2."""
    records = jsonl(build, "vam-dynamics-figures", "--max-joint-velocity", "360",
                    "--max-joint-acceleration", "3600", "--repeats", "1")
    summary = next(r for r in records if r.get("record") == "summary")
    q18 = next(r for r in records if r.get("id") == "q18" and r.get("record") == "query")
    planned = summary["planned"]
    return {
        "dynamics.kinematic_exceeding": f"{summary['kinematic_exceeding']} of {planned}",
        "dynamics.kinematic_peak_ratio_max": times(summary["kinematic_peak_ratio_max"]),
        "dynamics.schedule_improved": f"{summary['time_schedule_improved']} of {planned}",
        "dynamics.schedule_gain_best": percent(summary["time_schedule_gain_best"]),
        "dynamics.schedule_gain_median": percent(summary["time_schedule_gain_median"]),
        "dynamics.q18_peaks": f"{q18['vam_peak_torque_nm']:.2f} against {q18['best_single_peak_torque_nm']:.2f} N·m",
    }


SOURCES = [dynamics_figures]


def quotes():
    """(path, id, text) of every marked figure, and the paths with a marker left open."""
    found, broken = [], []
    for rel in DOCS:
        path = os.path.join(ROOT, rel)
        if not os.path.exists(path):
            continue
        text = open(path, encoding="utf-8").read()
        for m in MARK.finditer(text):
            found.append((rel, m.group(1), m.group(2)))
        if len(OPEN.findall(text)) != len(MARK.findall(text)) or text.count("<!--/fig-->") != len(MARK.findall(text)):
            broken.append(rel)
    return found, broken


def regenerate(build):
    figures = {}
    for source in SOURCES:
        figures.update(source(build))
    return figures


def main(argv):
    if len(argv) < 2 or argv[1] not in ("check", "write", "list") or (argv[1] != "list" and len(argv) != 3):
        print(__doc__, file=sys.stderr)
        return 2
    found, broken = quotes()
    if argv[1] == "list":
        for rel, fid, text in found:
            print(f"{fid}\t{rel}\t{text}")
        return 0
    figures = regenerate(argv[2])
    problems = [f"{rel}: a figure marker is not closed (<!--fig:ID-->text<!--/fig-->)" for rel in broken]
    quoted = {fid for _, fid, _ in found}
    problems += [f"{rel}: unknown figure {fid}" for rel, fid, _ in found if fid not in figures]
    problems += [f"figure {fid} is quoted nowhere" for fid in sorted(set(figures) - quoted)]
    if argv[1] == "check":
        for rel, fid, text in found:
            if fid in figures and text != figures[fid]:
                problems.append(f"{rel}: {fid} quotes {text!r}, the program gives {figures[fid]!r}")
        for p in problems:
            print("doc-figures:", p, file=sys.stderr)
        print(f"doc-figures: {len(found)} quoted figures, {len(problems)} problems", file=sys.stderr)
        return 1 if problems else 0
    for rel in sorted({rel for rel, _, _ in found}):
        path = os.path.join(ROOT, rel)
        text = open(path, encoding="utf-8").read()
        new = MARK.sub(lambda m: f"<!--fig:{m.group(1)}-->{figures.get(m.group(1), m.group(2))}<!--/fig-->", text)
        if new != text:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new)
            print(f"doc-figures: rewrote {rel}", file=sys.stderr)
    for p in problems:
        print("doc-figures:", p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
