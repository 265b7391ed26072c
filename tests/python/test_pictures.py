"""The SVG pictures of `vam` read as XML: every text inside the canvas (no cut-off legend),
no two texts overlapping, the legend naming exactly the modes and obstacles drawn, one
colour per mode shared with vam.mode_colours, and obstacles that look like no mode."""

import itertools
import json
import os
import pathlib
import re
import shutil
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import vam
from conftest import needs_planner, run_cli

SVG = "{http://www.w3.org/2000/svg}"
# The layout's own text metrics (kSvgCharWidthEm in workspace_svg.hpp): a character at
# most 0.6 em wide, 0.8 em above the baseline and 0.25 em below.
CHAR_EM, ASCENT, DESCENT = 0.6, 0.8, 0.25


def texts(root):
    """(text, box) of every unrotated <text>, box = (left, top, right, bottom) estimated."""
    out = []
    for t in root.iter(SVG + "text"):
        if "transform" in t.attrib:
            continue
        body = "".join(t.itertext())
        size = float(t.get("font-size", root.get("font-size", "16")))
        x, y = float(t.get("x")), float(t.get("y"))
        width = CHAR_EM * size * len(body)
        anchor = t.get("text-anchor", "start")
        left = x - width / 2 if anchor == "middle" else x - width if anchor == "end" else x
        out.append((body, (left, y - ASCENT * size, left + width, y + DESCENT * size)))
    return out


def overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def check_layout(path):
    """Parses the picture; asserts no text leaves the canvas and no two overlap; returns the root."""
    root = ET.parse(path).getroot()
    width, height = float(root.get("width")), float(root.get("height"))
    boxes = texts(root)
    assert boxes, f"{path}: no text"
    for body, (l, t, r, b) in boxes:
        assert l >= 0 and r <= width and t >= 0 and b <= height, f"{path}: {body!r} is cut off ({l:.0f}..{r:.0f} of {width:.0f})"
    for (s1, b1), (s2, b2) in itertools.combinations(boxes, 2):
        assert not overlap(b1, b2), f"{path}: {s1!r} overlaps {s2!r}"
    return root


def plot_right(root):
    """The right edge of the plot: its black frame."""
    for r in root.iter(SVG + "rect"):
        if r.get("fill") == "none" and r.get("stroke") == "black":
            return float(r.get("x")) + float(r.get("width"))
    raise AssertionError("no plot frame")


def legend(root):
    """The legend's entries, wrapped lines joined."""
    right = plot_right(root)
    lines = [(float(t.get("y")), "".join(t.itertext())) for t in root.iter(SVG + "text")
             if "transform" not in t.attrib and float(t.get("x")) > right]
    entries, last = [], None
    for y, body in sorted(lines):
        if last is not None and y - last < 15:  # a wrapped line continues its entry
            entries[-1] += " " + body
        else:
            entries.append(body)
        last = y
    return entries


def rgb(colour):
    return tuple(int(colour[i:i + 2], 16) for i in (1, 3, 5))


def distance(a, b):
    return sum((x - y) ** 2 for x, y in zip(rgb(a), rgb(b))) ** 0.5


def test_mode_colours_are_distinct_and_unlike_the_obstacles():
    colours = vam.mode_colours
    assert len(colours) == 8 and len(set(colours)) == 8
    for a, b in itertools.combinations(colours, 2):
        assert distance(a, b) > 60, (a, b)
    for c in colours:
        for obstacle in ("#a0522d", "#d2a679"):  # palette.hpp's obstacle colours
            assert distance(c, obstacle) > 60, (c, obstacle)


@needs_planner
def test_plan_svg_legend_matches_the_path_and_no_label_overlaps(cli, tmp_path):
    p = run_cli(cli, ["plan", "--iterations", "400", "--out", "p.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    root = check_layout(tmp_path / "plan.svg")
    plan = json.loads((tmp_path / "p.json").read_text())
    w = plan["waypoints"]
    moving = {a["mode"] for a, b in zip(w, w[1:]) if a["mode"] == b["mode"]}
    entries = legend(root)
    listed = {int(m.group(1)) for e in entries if (m := re.match(r"mode (\d)", e))}
    assert listed == moving
    # The path's strokes are the modes' colours, and only those.
    strokes = {pl.get("stroke") for pl in root.iter(SVG + "polyline") if pl.get("stroke-width") == "3.00"}
    assert strokes == {vam.mode_colours[m - 1] for m in moving}
    # Every switch is labelled, and so are the ends; the driven-joint dots are explained.
    labels = [body for body, _ in texts(root)]
    assert sum(bool(re.fullmatch(r"switch \d+: \d to \d", body)) for body in labels) == plan["switches"]
    assert "start" in labels and "goal" in labels
    assert any(e.startswith("driven joint") for e in entries)
    assert any(e.startswith("joint not driven") for e in entries)


# wall_gap's walls are on every layer, pegs' pegs on the link layers only (the platform
# passes over them): each legend entry says which.
@needs_planner
@pytest.mark.parametrize("name,blocks", [("wall_gap.json", "block the links and the platform"),
                                         ("pegs.json", "block the links, not the platform")])
def test_scene_pictures_say_what_each_obstacle_blocks(cli, tmp_path, name, blocks):
    source = vam_source() / "examples" / "scenes" / name
    shutil.copy(source, tmp_path / name)
    scene = json.loads(source.read_text())
    n = len(scene["obstacles"])
    p = run_cli(cli, ["plan", "--iterations", "3000", "--scene", name, "--out", "s.json", "--svg", "s.svg"],
                cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    p = run_cli(cli, ["workspace", "--table", "2", "--grid", "61", "--scene", name, "--svg", "maps"],
                cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    for picture in (tmp_path / "s.svg", tmp_path / "maps" / "scene_phi.svg"):
        root = check_layout(picture)
        # The obstacles' numbers: the 10 px texts in the plot.
        numbers = sorted(int(t.text) for t in root.iter(SVG + "text")
                         if t.text and t.text.isdigit() and float(t.get("font-size", 0)) == 11
                         and t.get("paint-order") == "stroke")
        assert numbers == list(range(1, n + 1)), picture
        entries = [e for e in legend(root) if e.startswith("obstacle")]
        named = [int(k) for e in entries for k in re.match(r"obstacles? ([\d, ]+):", e).group(1).split(", ")]
        assert sorted(named) == list(range(1, n + 1)), entries
        assert all(e.endswith(blocks) for e in entries), entries
        assert not any("obstacle k" in e for e in legend(root))
    for picture in (tmp_path / "maps").glob("*.svg"):
        check_layout(picture)


def vam_source():
    return pathlib.Path(os.environ["VAM_SOURCE_DIR"])


def test_the_browser_pages_use_the_same_mode_colours(cli, tmp_path):
    # vam serve's page keeps its own copy of the palette: it must be the same.
    app = (vam_source() / "server" / "web" / "app.js").read_text()
    listed = re.search(r"const MODE_COLOURS = \[([^\]]*)\]", app).group(1)
    assert tuple(re.findall(r'"(#[0-9a-f]{6})"', listed)) == tuple(vam.mode_colours)
    if not hasattr(vam, "plan"):
        return
    p = run_cli(cli, ["plan", "--iterations", "300", "--out", "p.json", "--animate", "a.html"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    page = (tmp_path / "a.html").read_text()
    data = json.loads(re.search(r"const D = (\{.*?\});\n", page, re.S).group(1))
    assert tuple(data["mode_colours"]) == tuple(vam.mode_colours)


def test_design_pictures_fit_and_have_round_ticks(cli, tmp_path):
    p = run_cli(cli, ["design", "--budget", "6", "--global-grid", "41", "--local-grid", "41", "--out", "best.json",
                      "--report", "report.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    for name in ("report-convergence.svg", "report-rdw.svg"):
        check_layout(tmp_path / name)
    root = ET.parse(tmp_path / "report-convergence.svg").getroot()
    # The y axis: ticks at round values (1, 2 or 5 times a power of ten, evenly spaced) and a label.
    ticks = [float(t.text) for t in root.iter(SVG + "text") if t.get("text-anchor") == "end"]
    assert len(ticks) >= 3 and ticks[0] == 0
    step = ticks[1] - ticks[0]
    mantissa = step / 10 ** np.floor(np.log10(step))
    assert min(abs(mantissa - m) for m in (1, 2, 5, 10)) < 1e-9, ticks
    assert all(abs((b - a) - step) < 1e-9 for a, b in zip(ticks, ticks[1:])), ticks
    assert any("rotate" in t.get("transform", "") and "radius" in "".join(t.itertext()) for t in root.iter(SVG + "text"))
