"""HTTP test of `vam serve` (docs/serve.md): every endpoint against the library's own
numbers (the `vam` program's outputs for the same inputs), bad inputs with their status
and message while the server keeps serving, limits at and past their bound, a bounded
load test, and a clean exit on SIGTERM and SIGINT.

Usage: test_server.py PATH_TO_VAM. Standard library only."""

import csv
import http.client
import io
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_support  # noqa: E402

VAM = sys.argv[1]
MAX_BODY = 200000
MAX_PLAN_TIME = 5
TALLY = server_support.Tally()
check = TALLY.check
request = server_support.request


def start_server(*extra):
    return server_support.start_server(VAM, *extra)


HERE = os.path.dirname(os.path.abspath(__file__))
TABLETOP = os.path.join(HERE, "..", "..", "examples", "geometries", "tabletop.json")
# An obstacle on the platform at the first test pose, and one far from everything.
EDITED_SCENE = {"obstacles": [{"circle": {"center": [5.0, 2.9], "radius": 0.3}},
                              {"polygon": [[1.0, 6.5], [2.0, 6.5], [1.5, 7.2]]}]}


def vam_indices(rows, scene=None):
    """`vam indices` on (x, y, phi_deg, mode) rows, as a list of dicts of floats."""
    text = "x,y,phi_deg,mode\n" + "".join(f"{x!r},{y!r},{p!r},{m}\n" for x, y, p, m in rows)
    with tempfile.TemporaryDirectory() as d:
        extra = []
        if scene is not None:
            extra = ["--scene", os.path.join(d, "scene.json")]
            with open(extra[1], "w") as f:
                json.dump(scene, f)
        out = subprocess.run([VAM, "indices", *extra], input=text, capture_output=True, text=True,
                             check=True).stdout
    return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(io.StringIO(out))]


def test_indices(base):
    poses = [[5.0, 2.9, 0.0], [4.2, 0.25, 10.0], [7.65, 3.6, 10.0], [5.3, 3.1, -20.0], [50.0, 50.0, 0.0]]
    status, doc = request(base, "/api/indices", {"poses": poses, "mode": 0})
    check(status == 200, f"indices mode 0: status {status} {doc}")
    reference = vam_indices([(x, y, p, 0) for x, y, p in poses])
    for i, pose in enumerate(poses):
        for n in range(8):
            row = reference[8 * i + n]
            check(doc["inv_kappa"][i][n] == row["inv_kappa"], f"inv_kappa of pose {i} mode {n + 1}")
            check(doc["psi_deg"][i][n] == row["psi_deg"], f"psi_deg of pose {i} mode {n + 1}")
            check(doc["valid"][i][n] == bool(row["valid"]), f"valid of pose {i} mode {n + 1}")
        check(doc["reachable"][i] == bool(reference[8 * i]["reachable"]), f"reachable of pose {i}")
    check(doc["posture"][4] is None and doc["reachable"][4] is False, "unreachable pose: no posture")
    check(len(doc["alpha_deg"][0]) == 3, "joint angles per pose")
    status, doc = request(base, "/api/indices", {"poses": poses[:2], "mode": 3})
    reference = vam_indices([(x, y, p, 3) for x, y, p in poses[:2]])
    check(status == 200 and doc["inv_kappa"] == [r["inv_kappa"] for r in reference], "indices mode 3")
    # The page's edited scene: the validity and collision columns are those of `vam indices --scene`.
    status, doc = request(base, "/api/indices", {"poses": poses, "mode": 0, "scene": EDITED_SCENE})
    check(status == 200, f"indices with a scene: {status} {str(doc)[:200]}")
    reference = vam_indices([(x, y, p, 0) for x, y, p in poses], EDITED_SCENE)
    check([bool(v) for row in doc["valid"] for v in row] == [bool(r["valid"]) for r in reference],
          "indices valid with a scene equal vam indices --scene")
    check(doc["collision_free"] == [bool(reference[8 * i]["collision_free"]) for i in range(len(poses))],
          "indices collision_free (per pose) with a scene equal vam indices --scene")
    check(doc["collision_free"][0] is False and doc["collision_free"][2] is True,
          "the obstacle collides at pose 0, not at pose 2")
    status, plain = request(base, "/api/indices", {"poses": poses[:1], "mode": 0})
    check(plain.get("collision_free", [True])[0] is True and any(plain["valid"][0]),
          "the served scene is unchanged by a request's scene")
    status, doc = request(base, "/api/indices", {"poses": poses, "scene": {"obstacles": [{"circle": {"radius": -1}}]}})
    check(status == 400 and "scene" in doc["error"], f"indices with a bad scene: {status} {doc}")


def test_map(base):
    status, doc = request(base, "/api/map?phi_deg=10&grid=20")
    check(status == 200, f"map: status {status}")
    rows = [(x, y, 10.0, 0) for y in doc["y"] for x in doc["x"]]
    reference = vam_indices(rows)
    counts = [sum(int(reference[8 * k + n]["valid"]) for n in range(8)) for k in range(len(rows))]
    flat = [c for row in doc["valid_modes"] for c in row]
    check(len(doc["valid_modes"]) == len(doc["y"]) and all(len(r) == len(doc["x"]) for r in doc["valid_modes"]),
          "map rows by y")
    check(flat == counts, "map counts equal vam indices")
    check(max(flat) > 0, "some position valid in a mode")
    status, doc = request(base, "/api/map?phi_deg=0&grid=1001")
    check(status == 200 and max(len(doc["x"]), len(doc["y"])) == 1001, "map at the grid cap")
    status, doc = request(base, "/api/map?grid=1002")
    check(status == 400 and "1001" in doc["error"], f"map past the cap: {status} {doc}")
    # POST with the page's edited scene: the counts of `vam indices --scene`.
    status, doc = request(base, "/api/map", {"phi_deg": 10, "grid": 20, "scene": EDITED_SCENE})
    check(status == 200, f"map with a scene: {status} {str(doc)[:200]}")
    reference = vam_indices(rows, EDITED_SCENE)
    scene_counts = [sum(int(reference[8 * k + n]["valid"]) for n in range(8)) for k in range(len(rows))]
    scene_flat = [c for row in doc["valid_modes"] for c in row]
    check(scene_flat == scene_counts, "map with a scene equals vam indices --scene")
    check(scene_flat != flat, "the obstacle changes the map")
    status, doc = request(base, "/api/map", {"phi_deg": 10, "grid": 20})
    check(status == 200 and [c for row in doc["valid_modes"] for c in row] == flat, "POST map without a scene")
    for body, text in (({"grid": 1002}, "1001"), ({"grid": 2.5}, "grid"), ({"phi_deg": "1"}, "phi_deg"),
                       ({"size": 3}, "size"), ({"scene": []}, "scene")):
        status, doc = request(base, "/api/map", body)
        check(status == 400 and text in doc["error"], f"POST map {body}: {status} {doc}")


def plan_reference(start, goal, iterations):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "plan.json")
        subprocess.run([VAM, "plan", "--start", ",".join(map(str, start)), "--goal", ",".join(map(str, goal)),
                        "--iterations", str(iterations), "--seed", "3", "--out", out], check=True,
                       capture_output=True)
        with open(out) as f:
            return json.load(f)


def test_plan(base):
    start, goal = [4.2, 0.25, 10.0], [7.65, 3.6, 10.0]
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "iterations": 3000, "seed": 3})
    check(status == 200 and doc.get("status") == "solved", f"plan: {status} {str(doc)[:200]}")
    check("warnings" not in doc, f"no warning for a plan whose options all count: {doc.get('warnings')}")
    reference = plan_reference(start, goal, 3000)
    for key in ("cost", "length", "switches", "waypoints"):
        check(doc.get(key) == reference[key], f"plan {key} equals vam plan's")
    check(doc["switches"] >= 1, "the demonstration query switches")
    t = doc.get("trajectory", {})
    check(t.get("duration_s", 0) > 0 and len(t["samples"]["t"]) > 2, "plan has its trajectory")
    check_rates(t["samples"], t["limits"]["max_velocity_deg_s"], "default geometry")
    check("torque" not in t["samples"], "no torques without dynamics")
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "time": MAX_PLAN_TIME + 0.5})
    check(status == 400 and str(MAX_PLAN_TIME) in doc["error"], f"time past the cap: {doc}")
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "time": MAX_PLAN_TIME,
                                               "iterations": 500})
    check(status == 200, f"time at the cap: {status} {str(doc)[:200]}")
    # The option with no effect is named as vam plan names it, with the API's key.
    with tempfile.TemporaryDirectory() as folder:
        cli = subprocess.run([VAM, "plan", "--start", ",".join(map(str, start)), "--goal", ",".join(map(str, goal)),
                              "--time", "1", "--iterations", "500", "--out", os.path.join(folder, "plan.json")],
                             capture_output=True, text=True, check=True)
    cli_warnings = [line[len("vam: warning: "):].replace("--", "") for line in cli.stderr.splitlines()
                    if line.startswith("vam: warning: ")]
    check(len(cli_warnings) == 1 and doc.get("warnings") == cli_warnings,
          f"time beside iterations is warned about as vam plan does: {doc.get('warnings')} / {cli_warnings}")
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "iterations": 200001})
    check(status == 400 and "200000" in doc["error"], f"iterations past the cap: {doc}")
    status, doc = request(base, "/api/plan", {"start": [50, 50, 0], "goal": goal})
    check(status == 400 and "reachable" in doc["error"], f"unreachable start: {doc}")
    # Limits per joint: a number or an array of three, each joint within its own.
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "iterations": 3000, "seed": 3,
                                              "max_joint_velocity": [45, 30, 45]})
    check(status == 200 and doc.get("status") == "solved", f"plan with per-joint limits: {status} {str(doc)[:200]}")
    t = doc.get("trajectory", {})
    check(t.get("limits", {}).get("max_joint_velocity_deg_s") == [45, 30, 45], f"per-joint limits shown: {t.get('limits')}")
    peaks = [max(abs(row[j]) for row in t["samples"]["qd_deg_s"]) for j in range(3)]
    check(peaks[1] <= 30 * 1.0001 and max(peaks) <= 45 * 1.0001 and peaks[1] > 0.9 * 30,
          f"each joint within its own limit, joint 2 binding: {peaks}")
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "max_joint_velocity": [45, 30]})
    check(status == 400 and doc["error"].startswith("max_joint_velocity: expected one number"), f"two numbers: {doc}")
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "max_joint_velocity": [45, "fast", 45]})
    check(status == 400 and doc["error"].startswith("max_joint_velocity[1]: must be a number"), f"a text joint: {doc}")


def check_rates(samples, limit, what):
    """The joint speeds against central differences of the joint angles (an independent
    estimate; the samples are 0.01 s apart, the accelerations at most 90 deg/s^2), and
    within the velocity limit."""
    t, q, qd = samples["t"], samples["q_deg"], samples["qd_deg_s"]
    check(len(qd) == len(t) and all(len(v) == 3 for v in qd), f"{what}: a joint speed triple per sample")
    worst, compared = 0.0, 0
    for i in range(1, len(t) - 1):
        h0, h1 = t[i] - t[i - 1], t[i + 1] - t[i]
        if samples["mode"][i - 1] != samples["mode"][i + 1] or min(h0, h1) < 1e-3 or max(h0, h1) > 0.0101:
            continue
        for j in range(3):
            fd = (q[i + 1][j] - q[i - 1][j]) / (h0 + h1)
            worst = max(worst, abs(fd - qd[i][j]))
        compared += 1
    check(compared > len(t) // 2, f"{what}: speeds compared at {compared} of {len(t)} samples")
    check(worst < 1.0, f"{what}: joint speeds differ from central differences by {worst:.3f} deg/s")
    peak = max(abs(v) for row in qd for v in row)
    check(0.5 * limit < peak <= limit * 1.0001, f"{what}: peak joint speed {peak:.3f} deg/s against {limit}")


def test_dynamics():
    """With the table-top geometry (a dynamics object) the samples carry the torques of
    `vam plan --trajectory`'s CSV at the same times."""
    proc, base = start_server("--geometry", TABLETOP)
    try:
        start, goal = [4.2, 0.25, 10.0], [7.65, 3.6, 10.0]
        status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "iterations": 3000, "seed": 3})
        check(status == 200 and doc.get("status") == "solved", f"table-top plan: {status} {str(doc)[:200]}")
        if status != 200 or doc.get("status") != "solved":
            return
        samples = doc["trajectory"]["samples"]
        check_rates(samples, doc["trajectory"]["limits"]["max_velocity_deg_s"], "table-top")
        check(request(base, "/api/options")[1]["served"]["torque_limit"] is True, "the table-top serves a torque limit")
        check("torque" in samples and len(samples["torque"]) == len(samples["t"]), "table-top samples have torques")
        with tempfile.TemporaryDirectory() as d:
            csv_path = os.path.join(d, "t.csv")
            subprocess.run([VAM, "plan", "--geometry", TABLETOP, "--start", ",".join(map(str, start)),
                            "--goal", ",".join(map(str, goal)), "--iterations", "3000", "--seed", "3",
                            "--out", os.path.join(d, "plan.json"), "--trajectory", csv_path],
                           check=True, capture_output=True)
            with open(csv_path) as f:
                rows = list(csv.DictReader(f))
        by_t = {round(float(r["t"]), 9): r for r in rows}
        matched, worst = 0, 0.0
        for i, t in enumerate(samples["t"]):
            r = by_t.get(round(t, 9))
            if r is None:
                continue
            matched += 1
            worst = max(worst, max(abs(float(r[f"tau{j + 1}"]) - samples["torque"][i][j]) for j in range(3)))
        check(matched > 0.9 * len(samples["t"]), f"table-top: {matched} of {len(samples['t'])} samples in the CSV")
        check(worst < 1e-6, f"table-top torques differ from vam plan --trajectory by {worst}")
        peak = max(abs(v) for row in samples["torque"] for v in row)
        check(peak > 0 and doc["trajectory"]["limits"]["max_torque"] is not None, "torques and their limit")
    finally:
        stop(proc, signal.SIGTERM)


def test_roadmap():
    """`vam serve --roadmap`: plans equal `vam plan --roadmap`'s, with another --scene too
    (the roadmap repaired for it); the mismatch errors of `vam plan --roadmap`; a
    request's scene other than the roadmap's is 400."""
    with tempfile.TemporaryDirectory() as d:
        rm = os.path.join(d, "rm.bin")
        subprocess.run([VAM, "roadmap", "build", "--quiet", "--samples", "3000", "--seed", "2", "--out", rm],
                       check=True, capture_output=True)
        start, goal = [4.2, 0.25, 10.0], [7.65, 3.6, 10.0]
        out = os.path.join(d, "plan.json")
        subprocess.run([VAM, "plan", "--roadmap", rm, "--start", ",".join(map(str, start)),
                        "--goal", ",".join(map(str, goal)), "--seed", "4", "--out", out], check=True,
                       capture_output=True)
        with open(out) as f:
            reference = json.load(f)
        proc, base = start_server("--roadmap", rm)
        try:
            status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "seed": 4})
            check(status == 200 and doc.get("planner") == "roadmap", f"roadmap plan: {status} {str(doc)[:200]}")
            check(request(base, "/api/options")[1]["served"]["roadmap"] is True, "GET /api/options says it serves a roadmap")
            for key in ("status", "cost", "length", "switches", "waypoints"):
                check(doc.get(key) == reference.get(key), f"roadmap plan {key} equals vam plan --roadmap's")
            check(len(doc.get("trajectory", {}).get("samples", {}).get("t", [])) > 2, "roadmap plan's trajectory")
            # Plans on a roadmap run at once: eight together all answer 200.
            results = []
            threads = [threading.Thread(target=lambda k=k: results.append(
                request(base, "/api/plan", {"start": start, "goal": goal, "seed": k + 1})[0])) for k in range(8)]
            for th in threads:
                th.start()
            for th in threads:
                th.join()
            check(results == [200] * 8, f"concurrent roadmap plans: {results}")
            # A scene other than the roadmap's: the roadmap is repaired for it, as
            # `vam plan --roadmap --scene` does, and the answer says what was re-checked.
            status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "scene": EDITED_SCENE})
            repair = doc.get("roadmap_repair", {})
            check(status == 200 and doc["status"] in ("solved", "no_path") and repair.get("obstacles_added", 0) > 0
                  and repair.get("poses_checked", 0) > 0, f"a scene other than the roadmap's: {status} {doc}")
            status, doc = request(base, "/api/plan", {"start": [50, 50, 0], "goal": goal})
            check(status == 400 and "reachable" in doc["error"], f"roadmap: unreachable start: {doc}")
        finally:
            stop(proc, signal.SIGTERM)
        # Another scene: the roadmap is repaired for it at start-up, and plans are those of
        # `vam plan --roadmap --scene` (section 13).
        pegs = {"obstacles": [{"circle": {"center": c, "radius": 0.25}, "layers": [0, 1]}
                              for c in ([3.2, 0.9], [7.62, 2.32], [4.18, 5.44])],  # examples/scenes/pegs.json
                "link_radius": 0.1, "clearance": 0.02, "layers": {"proximal": 0, "distal": 1, "platform": 2}}
        scene = os.path.join(d, "scene.json")
        with open(scene, "w") as f:
            json.dump(pegs, f)
        repaired_out = os.path.join(d, "repaired.json")
        subprocess.run([VAM, "plan", "--roadmap", rm, "--scene", scene, "--start", ",".join(map(str, start)),
                        "--goal", ",".join(map(str, goal)), "--seed", "4", "--out", repaired_out], check=True,
                       capture_output=True)
        with open(repaired_out) as f:
            repaired = json.load(f)
        check("roadmap_repair" in repaired, "vam plan --roadmap --scene reports its repair")
        proc, base = start_server("--roadmap", rm, "--scene", scene)
        try:
            status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "seed": 4})
            check(status == 200 and doc.get("waypoints") == repaired.get("waypoints"),
                  f"a plan on the repaired roadmap equals vam plan --roadmap --scene's: {status} {str(doc)[:200]}")
            # ... and says what the start-up repair did, as vam plan's plan.json does.
            served_repair = {k: v for k, v in doc.get("roadmap_repair", {}).items() if k != "time_s"}
            file_repair = {k: v for k, v in repaired["roadmap_repair"].items() if k != "time_s"}
            check(served_repair == file_repair, f"the answer's roadmap_repair is vam plan's: {served_repair} {file_repair}")
            status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "scene": pegs})
            check(status == 200, f"a plan in the served scene on the repaired roadmap: {status} {str(doc)[:200]}")
        finally:
            stop(proc, signal.SIGTERM)
        err = proc.stderr.read()
        check("repaired in" in err and "obstacles added" in err, f"serve says it repaired the roadmap: {err!r}")
        # The mismatch of `vam plan --roadmap`, with its message.
        geometry = os.path.join(d, "g.json")
        with open(geometry, "w") as f:
            json.dump({"proximal_lengths": [3.2, 3.0, 3.0]}, f)
        serve = subprocess.run([VAM, "serve", "--port", "0", "--roadmap", rm, "--geometry", geometry],
                               capture_output=True, text=True, timeout=30)
        plan = subprocess.run([VAM, "plan", "--roadmap", rm, "--geometry", geometry, "--start", "4.2,0.25,10",
                               "--goal", "7.65,3.6,10", "--out", out], capture_output=True, text=True, timeout=30)
        check(serve.returncode == 3 and plan.returncode == 3, f"mismatch exit: {serve.returncode} {plan.returncode}")
        check("--roadmap" in serve.stderr and "proximal_lengths" in serve.stderr and
              serve.stderr.strip().splitlines()[-1].split("--roadmap", 1)[1] ==
              plan.stderr.strip().splitlines()[-1].split("--roadmap", 1)[1],
              f"the same message as vam plan --roadmap: {serve.stderr!r} {plan.stderr!r}")
        with open(rm, "rb") as f:
            data = f.read()
        with open(rm, "wb") as f:
            f.write(data[: len(data) // 2])
        bad = subprocess.run([VAM, "serve", "--port", "0", "--roadmap", rm], capture_output=True, text=True,
                             timeout=30)
        check(bad.returncode == 3 and "truncated" in bad.stderr, f"truncated roadmap: {bad.returncode} {bad.stderr}")


def test_documents(base):
    status, geometry = request(base, "/api/geometry")
    check(status == 200 and len(geometry["base_points"]) == 3, "geometry document")
    status, scene = request(base, "/api/scene")
    check(status == 200 and "obstacles" in scene, "scene document")
    status, page = request(base, "/")
    check(status == 200 and "<svg" in page, "the page")
    for path in ("/app.js", "/style.css", "/index.html"):
        check(request(base, path)[0] == 200, f"asset {path}")


def test_options(base):
    """GET /api/options: the plan options POST /api/plan takes, as `vam plan --help` lists
    them (flag and default), each one read by the plan (a wrong value is 400 naming it),
    and the thresholds the server serves (the CLI's defaults)."""
    status, doc = request(base, "/api/options")
    check(status == 200 and doc.get("command") == "plan" and len(doc.get("options", [])) >= 15,
          f"GET /api/options: {status} {str(doc)[:200]}")
    if status != 200:
        return
    help_text = subprocess.run([VAM, "plan", "--help"], capture_output=True, text=True).stdout
    for o in doc["options"]:
        shown = re.search(rf"{re.escape(o['flag'])} [^\s=]+(=(\S+))?", help_text)
        check(shown is not None, f"{o['flag']} is in vam plan --help")
        if shown is not None and o["default"] is not None:
            check(shown.group(2) == o["default"], f"{o['flag']}: default {o['default']} as the CLI shows it ({shown.group(0)})")
        if o["key"] in ("start", "goal"):
            continue
        status, answer = request(base, "/api/plan", {"start": [4.2, 0.25, 10], "goal": [7.65, 3.6, 10], o["key"]: []})
        check(status == 400 and answer["error"].startswith(o["key"]) and "unknown" not in answer["error"],
              f"POST /api/plan reads {o['key']}: {status} {answer}")
    keys = {o["key"] for o in doc["options"]}
    check("min_inv_kappa" not in keys and "trajectory" not in keys, "only the server's options")
    served = doc["served"]
    for flag, key in (("--min-inv-kappa", "min_inv_kappa"), ("--max-psi", "max_psi_deg")):
        default = re.search(rf"{flag} \S+=(\S+)", help_text).group(1)
        check(served[key] == float(default), f"served {key} {served[key]} is the CLI's default {default}")
    check(served["roadmap"] is False and served["torque_limit"] is False, f"served: {served}")
    check(request(base, "/api/options", body={}, method="POST")[0] == 405, "POST /api/options is 405")


def raw_get(base, path):
    host, port = base[len("http://"):].split(":")
    c = http.client.HTTPConnection(host, int(port), timeout=10)
    c.request("GET", path)
    r = c.getresponse()
    return r.status, r.read().decode()


def test_bad_input(base):
    cases = [
        ("/api/indices", b"{\"poses\": [[1, 2, 3]", 400, "request body"),
        ("/api/indices", b"{\"poses\": [[NaN, 2, 3]]}", 400, "request body"),
        ("/api/indices", b"[1, 2]", 400, "object"),
        ("/api/indices", b"{\"poses\": [[1, 2, 3]], \"mode\": \"3\"}", 400, "mode"),
        ("/api/indices", b"{\"poses\": [[1, 2, 3]], \"mode\": 9}", 400, "mode"),
        ("/api/indices", b"{\"poses\": [[1, 2, true]]}", 400, "poses[0][2]"),
        ("/api/indices", b"{\"poses\": [[1, 2]]}", 400, "poses[0]"),
        ("/api/indices", b"{\"poses\": [], \"colour\": 1}", 400, "colour"),
        ("/api/indices", b"{\"poses\": [[1e999, 2, 3]]}", 400, ""),
        ("/api/indices", b"{\"poses\": " + b"[" * 5000 + b"]" * 5000 + b"}", 400, "request body"),
        ("/api/indices", b"{\"mode\": 1, \"mode\": 2, \"poses\": []}", 400, "mode"),
        ("/api/indices", b"", 400, "request body"),
        ("/api/indices", b"{\"poses\": [], \"\xff\": 1}", 400, "UTF-8"),
        ("/api/plan", b"{\"start\": [4.2, 0.25, 10]}", 400, "goal"),
        ("/api/plan", b"{\"start\": [4.2, 0.25, 10], \"goal\": [7.65, 3.6, 10], \"seed\": 0}", 400, "seed"),
        ("/api/plan", b"{\"start\": [4.2, 0.25, 10], \"goal\": [7.65, 3.6, 10], \"scene\": {\"walls\": 1}}", 400, "walls"),
        ("/api/plan", b"{\"start\": [4.2, 0.25, 10], \"goal\": [7.65, 3.6, 10], \"iterations\": 1.5}", 400, "iterations"),
    ]
    for path, raw, want, text in cases:
        status, doc = request(base, path, raw=raw, method="POST")
        check(status == want and isinstance(doc, dict) and text in doc.get("error", ""),
              f"{raw[:60]!r}: {status} {doc}")
    for query, text in (("phi_deg=abc", "phi_deg"), ("phi_deg=nan", "phi_deg"), ("grid=5", "grid"),
                        ("grid=2.5", "grid"), ("size=3", "size"),
                        ("phi_deg=1e308", "phi_deg: above the bound 1000000 deg"),
                        ("grid=-1e300", "grid: must be at least 10, got \"-1e300\""),
                        ("phi_deg=-2e6", "phi_deg: below the bound -1000000 deg")):
        status, doc = request(base, "/api/map?" + query)
        check(status == 400 and text in doc["error"], f"map {query}: {status} {doc}")
    status, doc = request(base, "/api/map", body={"phi_deg": 1e300, "grid": 20})
    check(status == 400 and "phi_deg: above the bound" in doc.get("error", ""), f"POST map phi_deg 1e300: {status} {doc}")
    status, doc = request(base, "/api/map?phi_deg=720.5&grid=20")
    check(status == 200 and abs(doc["phi_deg"] - 720.5) < 1e-9, f"map at 720.5 deg is answered and says its phi: {status} {doc.get('phi_deg')}")
    check(request(base, "/api/plan")[0] == 405, "GET /api/plan is 405")
    check(request(base, "/api/map", body={}, method="PUT")[0] == 405, "PUT /api/map is 405")
    check(request(base, "/api/indices", method="DELETE")[0] == 405, "DELETE /api/indices is 405")
    check(request(base, "/api/geometry", body={}, method="PUT")[0] == 405, "PUT /api/geometry is 405")
    for path in ("/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/etc/passwd", "/api/nothing", "/index.htm"):
        status, text = raw_get(base, path)
        check(status == 404 and "root:" not in text, f"{path}: {status}")
    # At and past the body limit: padding with spaces keeps the JSON valid.
    body = b"{\"poses\": [[5, 2.9, 0]]}"
    status, doc = request(base, "/api/indices", raw=body + b" " * (MAX_BODY - len(body)), method="POST")
    check(status == 200, f"body at the limit: {status}")
    try:
        status, doc = request(base, "/api/indices", raw=body + b" " * (MAX_BODY + 1 - len(body)), method="POST")
    except (ConnectionError, urllib.error.URLError) as e:
        status, doc = None, str(e)
    check(status == 413, f"body past the limit: {status} {doc}")


def test_mutations(base):
    """Seeded random mutations of valid bodies: only 200 or 400, always JSON, never a crash."""
    import random
    rng = random.Random(7)
    bodies = [("/api/indices", b'{"poses": [[5, 2.9, 10], [4.2, 0.25, 10]], "mode": 0}'),
              ("/api/plan", b'{"start": [4.2, 0.25, 10], "goal": [7.65, 3.6, 10], "iterations": 200, "seed": 2}')]
    bad = []
    for k in range(150):
        path, body = bodies[k % 2]
        b = bytearray(body)
        for _ in range(rng.randint(1, 4)):
            op, i = rng.randrange(3), rng.randrange(len(b))
            if op == 0:
                b[i] = rng.choice(b'{}[]",:0123456789-.eE ntfa\x00\xff')
            elif op == 1:
                del b[i]
            else:
                b.insert(i, rng.choice(b'{}[]",:019-e '))
        status, doc = request(base, path, raw=bytes(b), method="POST")
        if status not in (200, 400) or not isinstance(doc, dict) or (status == 400 and "error" not in doc):
            bad.append((bytes(b), status))
    check(not bad, f"mutated bodies: {bad[:3]}")


def test_load(base):
    """300 requests from 16 threads, none may fail."""
    errors, lock = [], threading.Lock()
    requests = [("/api/indices", {"poses": [[5.0, 2.9, k % 30]], "mode": 0}) if k % 3 == 0 else
                ("/api/map?phi_deg=%d&grid=30" % (k % 20), None) if k % 3 == 1 else ("/api/geometry", None)
                for k in range(300)]

    def worker(items):
        for path, body in items:
            try:
                status, doc = request(base, path, body)
                ok = status == 200 and isinstance(doc, dict)
            except Exception as e:  # noqa: BLE001 - any failure counts
                ok, status = False, repr(e)
            if not ok:
                with lock:
                    errors.append((path, status))

    threads = [threading.Thread(target=worker, args=(requests[i::16],)) for i in range(16)]
    t0 = time.time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    check(not errors, f"load test: {len(errors)} failures, e.g. {errors[:3]}")
    print(f"load: 300 requests from 16 threads in {time.time() - t0:.2f} s", flush=True)


def test_no_compression(base):
    """API answers are not compressed, even when the client accepts Brotli (cpp-httplib
    compresses at Brotli's highest quality, slower than computing a map)."""
    host, port = base[len("http://"):].split(":")
    c = http.client.HTTPConnection(host, int(port), timeout=30)
    c.request("GET", "/api/map?phi_deg=3&grid=100", headers={"Accept-Encoding": "gzip, deflate, br"})
    r = c.getresponse()
    body = r.read()
    check(r.status == 200 and r.getheader("Content-Encoding") is None and json.loads(body)["x"],
          f"the map is sent uncompressed: {r.getheader('Content-Encoding')}")
    check(r.getheader("Content-Type").startswith("application/json"), "JSON content type")


def test_keep_alive(base):
    """Requests on one connection are answered on it, each correctly and within the
    request timeout: the server keeps the connection open between them. (Their latency,
    where a Nagle stall would show as 40 ms per response, is a measured figure, not a
    check: scripts/serve_latency.py on keep-alive connections of five requests, and
    benchmarks/serve_load.py, whose clients keep their connections alive.)"""
    host, port = base[len("http://"):].split(":")
    body = b'{"poses": [[5, 2.9, 10]], "mode": 0}'
    status, expected = request(base, "/api/indices", json.loads(body))
    check(status == 200 and isinstance(expected, dict), f"indices on a fresh connection: {status}")
    for c in range(4):
        conn = http.client.HTTPConnection(host, int(port), timeout=30)
        sockets = []
        for k in range(5):
            conn.request("POST", "/api/indices", body=body, headers={"Content-Type": "application/json"})
            r = conn.getresponse()
            doc = json.loads(r.read())
            check(r.status == 200 and doc == expected,
                  f"keep-alive request {5 * c + k}: {r.status}, the same answer as a fresh connection's")
            check(not r.will_close, f"keep-alive request {5 * c + k}: the server keeps the connection open")
            sockets.append(conn.sock)
        check(all(s is sockets[0] for s in sockets), "the five requests went over one connection")
        conn.close()


def test_busy(base):
    """Two plans at once: the second waits --plan-wait (1 s), then is 503."""
    start, goal = [4.2, 0.25, 10.0], [7.65, 3.6, 10.0]
    first = {}
    t = threading.Thread(target=lambda: first.update(r=request(base, "/api/plan",
                                                               {"start": start, "goal": goal, "time": 4})))
    t.start()
    time.sleep(0.5)
    status, doc = request(base, "/api/plan", {"start": start, "goal": goal, "time": 1})
    check(status == 503 and "busy" in doc["error"], f"second plan while one runs: {status} {doc}")
    check(request(base, "/api/geometry")[0] == 200, "other requests served while a plan runs")
    t.join()
    check(first["r"][0] == 200, "the first plan finished")


def stop(proc, sig):
    proc.send_signal(sig)
    try:
        code = proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        code = "hung"
    check(code == 0, f"exit status after signal {sig}: {code}")


def main():
    proc, base = start_server("--max-body", str(MAX_BODY), "--max-plan-time", str(MAX_PLAN_TIME), "--plan-wait", "1")
    try:
        for test in (test_documents, test_options, test_indices, test_map, test_plan, test_bad_input, test_mutations, test_load,
                     test_no_compression, test_keep_alive, test_busy):
            test(base)
            check(proc.poll() is None, f"server alive after {test.__name__}")
    finally:
        stop(proc, signal.SIGTERM)
    test_dynamics()
    test_roadmap()
    proc, base = start_server()
    check(request(base, "/api/geometry")[0] == 200, "second server")
    # An idle keep-alive connection does not hold the exit back for long.
    host, port = base[len("http://"):].split(":")
    idle = http.client.HTTPConnection(host, int(port), timeout=10)
    idle.request("GET", "/api/geometry")
    idle.getresponse().read()
    t0 = time.time()
    stop(proc, signal.SIGTERM)
    check(time.time() - t0 < 9, f"exit with an idle connection took {time.time() - t0:.1f} s")
    idle.close()
    proc, base = start_server()
    port = base.rsplit(":", 1)[1]
    taken = subprocess.run([VAM, "serve", "--port", port], capture_output=True, text=True, timeout=10)
    check(taken.returncode == 1 and "cannot listen" in taken.stderr, f"a port in use: {taken.returncode}")
    for flags, text in ((["--max-body", "0"], "--max-body"), (["--max-plan-time", "-1"], "--max-plan-time"),
                        (["--port", "70000"], "--port"),
                        (["--plan-wait", "-1"], "--plan-wait"), (["--plan-wait", "nan"], "--plan-wait"),
                        (["--threads", "0"], "--threads"), (["--threads", "1025"], "--threads")):
        bad = subprocess.run([VAM, "serve", *flags], capture_output=True, text=True, timeout=10)
        check(bad.returncode == 3 and text in bad.stderr, f"serve {flags}: {bad.returncode} {bad.stderr}")
    stop(proc, signal.SIGINT)
    warn = subprocess.Popen([VAM, "serve", "--port", "0", "--host", "0.0.0.0"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    warn.stdout.readline()
    stop(warn, signal.SIGTERM)
    check("no authentication" in warn.stderr.read(), "warning for a non-loopback host")
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
