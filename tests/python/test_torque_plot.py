"""The torque plot of `vam plan --svg` (<stem>-torques.svg) and of the animation page.

The SVG is parsed as XML; the axes' mapping from data to pixels is recovered from the
tick labels alone (each tick is a group translated to its position, labelled with its
value), then every plotted point, limit line and switch band is mapped back and compared
with the trajectory CSV and plan.json that the same run wrote.
"""

import csv
import json
import math
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest

from conftest import run_cli

SVG = "{http://www.w3.org/2000/svg}"
SOURCE = os.environ.get("VAM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
TABLETOP = os.path.join(SOURCE, "examples", "geometries", "tabletop.json")
# Fast joints, so that the torque limit binds somewhere; on the table-top geometry this
# query (q20 of benchmarks/queries/queries.csv) switches once.
FAST = ["--max-joint-velocity", "2000", "--max-joint-acceleration", "100000", "--switch-duration", "0.1"]
QUERY = ["--start", "3.151,5.142,13.8", "--goal", "2.088,1.791,24.9", "--iterations", "300"]


def translate(element):
    m = re.fullmatch(r"translate\(([-0-9.e]+),([-0-9.e]+)\)", element.get("transform", ""))
    assert m, element.get("transform")
    return float(m.group(1)), float(m.group(2))


def axis_map(root, cls, coordinate):
    """(value -> pixel) as (scale, offset) fitted on the ticks of class `cls`; checks that
    the ticks are round (a step of 1, 2 or 5 times a power of ten) and collinear."""
    ticks = []
    for g in root.iter(SVG + "g"):
        if g.get("class") == cls:
            value = float(g.find(SVG + "text").text)
            ticks.append((value, translate(g)[coordinate]))
    assert len(ticks) >= 3, cls
    ticks.sort()
    steps = [b[0] - a[0] for a, b in zip(ticks, ticks[1:])]
    step = steps[0]
    assert all(abs(s - step) < 1e-9 * max(1.0, abs(step)) for s in steps), steps
    mantissa = step / 10 ** math.floor(math.log10(step))
    assert any(abs(mantissa - d) < 1e-9 for d in (1, 2, 5)), step
    (v0, p0), (v1, p1) = ticks[0], ticks[-1]
    scale = (p1 - p0) / (v1 - v0)
    for v, p in ticks:
        assert p == pytest.approx(p0 + scale * (v - v0), abs=0.02)
    return scale, p0 - scale * v0


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_plot(root, rows, summary, limits):
    """Everything the picture shows against the run's own CSV and plan.json."""
    xs, xo = axis_map(root, "xtick", 0)
    ys, yo = axis_map(root, "ytick", 1)
    # Axis labels with their units.
    texts = {t.get("class"): t.text for t in root.iter(SVG + "text") if t.get("class")}
    assert "(s)" in texts["xlabel"] and "(N\u00b7m)" in texts["ylabel"]
    # One polyline per actuator, drawn from a finer evaluation than the CSV: at least
    # 1000 points or one every 1 ms, whichever is fewer, and every CSV sample among them.
    lines = [p for p in root.iter(SVG + "polyline") if p.get("class") == "torque"]
    assert sorted(p.get("data-leg") for p in lines) == ["1", "2", "3"]
    assert len({p.get("stroke") for p in lines}) == 3
    span = max(abs(float(r[f"tau{i}"])) for r in rows for i in (1, 2, 3))
    duration = summary["duration_s"]
    plotted = {}
    for p in lines:
        leg = p.get("data-leg")
        points = [((x - xo) / xs, (y - yo) / ys)
                  for x, y in (tuple(map(float, pt.split(","))) for pt in p.get("points").split())]
        assert len(points) >= min(1000, duration / 1e-3) or len(points) >= len(rows)
        assert len(points) >= len(rows)
        times = [t for t, _ in points]
        assert times == sorted(times)
        for r in rows:
            t = float(r["t"])
            k = min(range(len(times)), key=lambda i: abs(times[i] - t))
            assert times[k] == pytest.approx(t, abs=2e-3)
            assert points[k][1] == pytest.approx(float(r[f"tau{leg}"]), abs=1e-3 * max(span, 1.0))
        plotted[leg] = [v for _, v in points]
    # The axis is scaled to the data (and zero): it covers them within a factor of two,
    # widened only to a limit within three times the data's extent on its side of zero.
    lo = min(0.0, min(min(v) for v in plotted.values()))
    hi = max(0.0, max(max(v) for v in plotted.values()))
    distinct = [limits[0]] if len(set(limits)) == 1 else limits
    expected = sorted(round(v, 2) for l in distinct for v, on in ((l, hi > 0 and l <= 3 * hi), (-l, lo < 0 and l <= -3 * lo))
                      if on)
    shown_lo, shown_hi = min([lo] + expected), max([hi] + expected)
    ticks = sorted(float(g.find(SVG + "text").text) for g in root.iter(SVG + "g") if g.get("class") == "ytick")
    assert ticks[0] <= shown_lo + 1e-3 * span and ticks[-1] >= shown_hi - 1e-3 * span
    assert ticks[-1] - ticks[0] <= 2.0 * (shown_hi - shown_lo)
    # The limits: dashed horizontal lines at the marked sides of +-max_torque.
    limit_lines = [l for l in root.iter(SVG + "line") if l.get("class") == "limit"]
    assert all(l.get("stroke-dasharray") for l in limit_lines)
    drawn = sorted(round((float(l.get("y1")) - yo) / ys, 2) for l in limit_lines)
    assert all(l.get("y1") == l.get("y2") for l in limit_lines)
    assert drawn == expected
    # The legend: one entry per leg, in the leg's colour, then the limit and the switches.
    legend = next(g for g in root.iter(SVG + "g") if g.get("class") == "legend")
    legs = [g for g in legend.iter(SVG + "g") if "actuator" in (g.get("class") or "").split()]
    assert len(legs) == 3
    colours = {p.get("data-leg"): p.get("stroke") for p in lines}
    for g in legs:
        assert g.find(SVG + "line").get("stroke") == colours[g.get("data-leg")]
        assert f"leg {g.get('data-leg')}" in g.find(SVG + "text").text
        # Each motor's peak and its margin to its limit, as printed.
        leg = int(g.get("data-leg"))
        peak = max(abs(v) for v in plotted[g.get("data-leg")])
        text = g.find(SVG + "text[@class='peak']").text
        m = re.fullmatch(r"peak ([-0-9.e]+) N\u00b7m, margin ([-0-9.e]+) N\u00b7m \(([-0-9]+) %\)", text)
        assert m, text
        assert float(m.group(1)) == pytest.approx(peak, rel=5e-3, abs=1e-3 * span)
        assert float(m.group(2)) == pytest.approx(limits[leg - 1] - peak, rel=5e-3, abs=2e-3 * span)
    # The switch holds: one shaded band per switch event, spanning its hold.
    bands = [g for g in root.iter(SVG + "g") if g.get("class") == "switch-hold"]
    events = summary["switch_events"]
    assert len(bands) == len(events)
    for g, e in zip(bands, events):
        rect = g.find(SVG + "rect")
        x0 = float(rect.get("x"))
        assert (x0 - xo) / xs == pytest.approx(e["t_start_s"], abs=2e-3)
        assert (x0 + float(rect.get("width")) - xo) / xs == pytest.approx(e["t_end_s"], abs=2e-3)
        assert f"{e['from_mode']}\u2192{e['to_mode']}" in g.find(SVG + "text").text


def test_plan_svg_companion_matches_the_trajectory(cli, tmp_path):
    run = run_cli(cli, ["plan", "--geometry", TABLETOP, *QUERY, *FAST, "--out", "plan.json", "--svg", "plan.svg",
                        "--trajectory", "t.csv", "--animate", "a.html"], cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "plan-torques.svg" in run.stdout
    summary = json.loads((tmp_path / "plan.json").read_text())["trajectory"]
    assert summary["switch_events"], "the query switches"
    rows = read_rows(tmp_path / "t.csv")
    check_plot(ET.parse(tmp_path / "plan-torques.svg").getroot(), rows, summary, [3.0, 3.0, 3.0])
    # The animation page shows the same plot, with a time cursor.
    page = (tmp_path / "a.html").read_text()
    m = re.search(r'<div id="torques">\s*(<svg.*?</svg>)', page, re.S)
    assert m, "the page has no torque plot"
    root = ET.fromstring(m.group(1))
    check_plot(root, rows, summary, [3.0, 3.0, 3.0])
    assert any(l.get("id") == "torque-cursor" for l in root.iter(SVG + "line"))


def test_per_leg_limits_and_gravity(cli, tmp_path):
    geometry = json.loads(open(TABLETOP).read())
    geometry["dynamics"]["max_torque"] = [3.0, 2.5, 3.5]
    geometry["dynamics"]["gravity"] = [0.0, -2.0]
    (tmp_path / "g.json").write_text(json.dumps(geometry))
    run = run_cli(cli, ["plan", "--geometry", "g.json", *QUERY, *FAST, "--out", "plan.json", "--svg", "pic.svg",
                        "--trajectory", "t.csv"], cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "pic-torques.svg" in run.stdout
    summary = json.loads((tmp_path / "plan.json").read_text())["trajectory"]
    check_plot(ET.parse(tmp_path / "pic-torques.svg").getroot(), read_rows(tmp_path / "t.csv"), summary,
               [3.0, 2.5, 3.5])


def test_companion_only_when_it_applies(cli, tmp_path):
    # No dynamics object: the trajectory carries no torques to plot.
    run = run_cli(cli, ["plan", *QUERY, "--out", "p.json", "--svg", "plan.svg", "--trajectory", "t.csv"], cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert not (tmp_path / "plan-torques.svg").exists() and "torques" not in run.stdout
    # Dynamics but no trajectory computed.
    run = run_cli(cli, ["plan", "--geometry", TABLETOP, *QUERY, "--out", "p.json", "--svg", "plan.svg"], cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert not (tmp_path / "plan-torques.svg").exists() and "torques" not in run.stdout
    # A picture path without the .svg ending has no stem to extend.
    run = run_cli(cli, ["plan", "--geometry", TABLETOP, *QUERY, "--out", "p.json", "--svg", "picture",
                        "--trajectory", "t.csv"], cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.json", "picture", "plan.svg", "t.csv"]
    # The companion may not replace another output: nothing is written then.
    for p in tmp_path.iterdir():
        p.unlink()
    run = run_cli(cli, ["plan", "--geometry", TABLETOP, *QUERY, "--out", "p.json", "--svg", "plan.svg",
                        "--trajectory", "plan-torques.svg"], cwd=tmp_path)
    assert run.returncode == 3 and "plan-torques.svg" in run.stderr
    assert list(tmp_path.iterdir()) == []


def test_animation_cursor_follows_the_playback(cli, tmp_path):
    """In headless Chromium the page's script moves the cursor to the time it shows."""
    if shutil.which("chromium") is None:
        if os.environ.get("VAM_REQUIRE_BROWSER"):
            pytest.fail("chromium is not installed")
        pytest.skip("chromium is not installed")
    run = run_cli(cli, ["plan", "--geometry", TABLETOP, *QUERY, "--out", "plan.json", "--animate", "a.html"],
                  cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    # On a busy machine the page may not have played a frame within a short virtual-time
    # budget: the budget doubles, up to three tries, until the status shows t > 0.
    for budget in (1500, 3000, 6000):
        dom = subprocess.run(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}",
             f"--virtual-time-budget={budget}", "--dump-dom", f"file://{tmp_path / 'a.html'}"],
            capture_output=True, text=True, timeout=120).stdout
        shown = re.search(r"t = ([0-9.]+) s of", dom)
        assert shown, "the script did not run"
        if float(shown.group(1)) > 0.0:
            break
    plot = re.search(r'<div id="torques">\s*(<svg.*?</svg>)', dom, re.S)
    assert plot
    root = ET.fromstring(plot.group(1))
    xs, xo = axis_map(root, "xtick", 0)
    cursor = next(l for l in root.iter(SVG + "line") if l.get("id") == "torque-cursor")
    assert cursor.get("x1") == cursor.get("x2")
    # The status prints t to two decimals.
    assert (float(cursor.get("x1")) - xo) / xs == pytest.approx(float(shown.group(1)), abs=0.006)
    assert float(shown.group(1)) > 0.0, "the playback did not advance"
