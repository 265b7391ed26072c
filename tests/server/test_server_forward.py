"""HTTP test of POST /api/forward (docs/serve.md, docs/forward-kinematics.md): one
reading and many, against `vam forward` on the same readings (the program's rows are
1-based, the server's 0-based), the working-mode filter, and bad bodies answered 400
naming the key while the server keeps serving.

Usage: test_server_forward.py PATH_TO_VAM. Standard library only."""

import csv
import io
import json
import os
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_support  # noqa: E402

VAM = sys.argv[1]
TALLY = server_support.Tally()
check = TALLY.check
request = server_support.request

# Readings (mode, q in degrees) of a planned trajectory, some with several solutions.
PLANNED = None


def start_server(*extra):
    return server_support.start_server(VAM, *extra)


def planned_readings(geometry_args):
    """(mode, [q1, q2, q3]) of every 10th row of a planned trajectory with a switch."""
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([VAM, "plan", "--iterations", "400", "--seed", "5", "--start", "4.2,0.25,10", "--goal",
                        "7.65,3.6,10", "--start-mode", "4", "--out", os.path.join(d, "p.json"), "--trajectory",
                        os.path.join(d, "t.csv"), *geometry_args], check=True, capture_output=True)
        with open(os.path.join(d, "t.csv")) as f:
            rows = list(csv.DictReader(f))
    return [(int(r["mode"]), [float(r["q1"]), float(r["q2"]), float(r["q3"])]) for r in rows[::10]]


def vam_forward(readings, extra=()):
    """`vam forward` on the readings: a list of dicts (numbers as floats, row as int)."""
    text = "mode,q1,q2,q3\n" + "".join(f"{m},{q[0]!r},{q[1]!r},{q[2]!r}\n" for m, q in readings)
    out = subprocess.run([VAM, "forward", *extra], input=text, capture_output=True, text=True, check=True).stdout
    rows = []
    for r in csv.DictReader(io.StringIO(out)):
        rows.append({"row": int(r["row"]), "working_mode": r["working_mode"],
                     **{k: float(r[k]) for k in ("x", "y", "phi_deg", "inv_kappa", "psi_deg")}})
    return rows


def compare(base, readings, extra, body_extra, what):
    status, doc = request(base, "/api/forward", {"readings": [{"mode": m, "q": q} for m, q in readings], **body_extra})
    check(status == 200, f"{what}: status {status} {doc}")
    if status != 200:
        return
    program = vam_forward(readings, extra)
    check(len(doc["x"]) == len(program) > 0, f"{what}: {len(doc['x'])} solutions, the program {len(program)}")
    check(doc["row"] == [r["row"] - 1 for r in program], f"{what}: rows (the program's are 1-based)")
    for key in ("x", "y", "phi_deg", "inv_kappa", "psi_deg", "working_mode"):
        check(doc[key] == [r[key] for r in program], f"{what}: {key}")
    counts = [doc["offsets"][k + 1] - doc["offsets"][k] for k in range(len(readings))]
    check(counts == [doc["row"].count(k) for k in range(len(readings))], f"{what}: offsets")
    # One reading alone gives what the list gives for it.
    k = max(range(len(readings)), key=lambda i: counts[i])
    status, one = request(base, "/api/forward", {"mode": readings[k][0], "q": readings[k][1], **body_extra})
    s = slice(doc["offsets"][k], doc["offsets"][k + 1])
    check(status == 200 and all(one[key] == doc[key][s] for key in ("x", "y", "phi_deg", "working_mode")),
          f"{what}: one reading {one}")
    check(isinstance(one.get("near_singularity"), bool) and "row" not in one, f"{what}: one reading's keys")


def test_bad_input(base):
    good = {"mode": 1, "q": [10, 20, 30]}
    cases = [
        ({"mode": 9, "q": [1, 2, 3]}, "mode: "),
        ({"mode": 2.5, "q": [1, 2, 3]}, "mode: "),
        ({"mode": "1", "q": [1, 2, 3]}, "mode: "),
        ({"q": [1, 2, 3]}, "mode: is required"),
        ({"mode": 1}, "q: is required"),
        ({"mode": 1, "q": [1, "x", 3]}, "q[1]: "),
        ({"mode": 1, "q": [1, 2]}, "q: "),
        ({"mode": 1, "q": [1, 2, 1e999]}, "request body"),
        ({"readings": [good, {"mode": 1, "q": [1, 2, None]}]}, "readings[1].q[2]: "),
        ({"readings": [good, {"mode": 0, "q": [1, 2, 3]}]}, "readings[1].mode: "),
        ({"readings": [good, {"mode": 1, "q": [1, 2, 3], "t": 0}]}, "readings[1].t: unknown key"),
        ({"readings": [good, 3]}, "readings[1]: "),
        ({"readings": good}, "readings: "),
        ({"readings": [good], **good}, "readings: "),
        ({**good, "working_mode": "+x+"}, "working_mode: must be one of"),
        ({**good, "geometry": {"drive": "parallelogram"}}, "geometry: unknown key"),
        ({**good, "start": [5, 2.5, 0]}, "start: unknown key"),
        ({**good, "tolerance": 1}, "tolerance: unknown key"),
        ({"readings": [good] * 10001}, "readings: at most 10000"),
    ]
    for body, start in cases:
        raw = json.dumps(body).replace("Infinity", "1e999").encode()
        status, doc = request(base, "/api/forward", raw=raw)
        check(status == 400 and isinstance(doc, dict) and doc.get("error", "").startswith(start),
              f"{body if len(json.dumps(body)) < 200 else start}: {status} {doc}")
    status, _ = request(base, "/api/forward")
    check(status == 405, f"GET /api/forward: {status}")


def main():
    proc, base = start_server()
    try:
        readings = planned_readings([])
        check(len({m for m, _ in readings}) >= 2, "the readings hold a switch")
        compare(base, readings, [], {}, "paper")
        compare(base, readings, ["--working-mode", "+++"], {"working_mode": "+++"}, "working mode +++")
        # A reading with no solution is an empty answer.
        status, doc = request(base, "/api/forward", {"mode": 1, "q": [10, 20, 30]})
        check(status == 200 and doc["x"] == [] and doc["near_singularity"] is False, f"no solution: {doc}")
        test_bad_input(base)
        check(proc.poll() is None, "server alive after the bad bodies")
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=20)
    # The served geometry is the one the answers are for.
    with tempfile.TemporaryDirectory() as d:
        g = os.path.join(d, "g.json")
        with open(g, "w") as f:
            f.write('{"drive": "parallelogram", "distal_lengths": [3.2, 2.9, 3.1]}')
        proc, base = start_server("--geometry", g)
        try:
            readings = planned_readings(["--geometry", g])
            compare(base, readings, ["--geometry", g], {}, "served geometry")
        finally:
            proc.send_signal(signal.SIGTERM)
            proc.wait(timeout=20)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
