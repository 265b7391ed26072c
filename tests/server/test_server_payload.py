"""The payload layer of `vam serve`'s /api/map (docs/dynamics.md, "Payload capacity")
against `vam workspace`'s payload_phi.csv for the same geometry, phi and grid; no layer
without a torque limit and gravity.

Usage: test_server_payload.py PATH_TO_VAM. Standard library only."""

import csv
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_support  # noqa: E402

VAM = sys.argv[1]
SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
UPRIGHT = os.path.join(SOURCE, "examples", "geometries", "tabletop_upright.json")
TALLY = server_support.Tally()
check = TALLY.check


def serve_map(geometry, query):
    proc, base = server_support.start_server(VAM, *(["--geometry", geometry] if geometry else []))
    try:
        status, doc = server_support.request(base, "/api/map?" + query)
        check(status == 200, f"/api/map?{query}: {status}")
        return doc
    finally:
        proc.terminate()
        proc.wait(timeout=30)


with tempfile.TemporaryDirectory() as work:
    run = subprocess.run([VAM, "workspace", "--table", "2", "--grid", "60", "--phi", "12", "--geometry", UPRIGHT,
                          "--svg", "maps"], cwd=work, capture_output=True, text=True, timeout=300)
    check(run.returncode == 0, run.stderr)
    with open(os.path.join(work, "maps", "payload_phi.csv"), newline="") as f:
        rows = list(csv.DictReader(f))

doc = serve_map(UPRIGHT, "phi_deg=12&grid=60")
check("payload_kg" in doc and "payload_mode" in doc, "the map has a payload layer")
xs, ys = doc["x"], doc["y"]
check(len(rows) == len(xs) * len(ys), f"{len(rows)} CSV rows for {len(xs)} x {len(ys)} nodes")
compared = valid = 0
for r in rows:
    i = min(range(len(xs)), key=lambda k: abs(xs[k] - float(r["x"])))
    j = min(range(len(ys)), key=lambda k: abs(ys[k] - float(r["y"])))
    check(abs(xs[i] - float(r["x"])) < 1e-9 and abs(ys[j] - float(r["y"])) < 1e-9, f"node ({r['x']}, {r['y']})")
    served, mode = doc["payload_kg"][j][i], doc["payload_mode"][j][i]
    if r["vam"] in ("", "inf"):
        check(served is None, f"({r['x']}, {r['y']}): served {served}, the CSV {r['vam']!r}")
    else:
        valid += 1
        check(served is not None and math.isclose(served, float(r["vam"]), abs_tol=1e-4),
              f"({r['x']}, {r['y']}): served {served} kg, the CSV {r['vam']} kg")
    check(mode == int(r["best_mode"]), f"({r['x']}, {r['y']}): mode {mode}, the CSV {r['best_mode']}")
    compared += 1
check(valid > 500, f"only {valid} positions hold a payload")

big = serve_map(UPRIGHT, "phi_deg=12&grid=202")
check("payload_kg" not in big and "valid_modes" in big, "no payload layer above 201 nodes")

plain = serve_map(None, "phi_deg=12&grid=40")
check("payload_kg" not in plain, "no payload layer without a torque limit and gravity")

print(f"{compared} nodes compared, {valid} with a payload", flush=True)
sys.exit(TALLY.summary())
