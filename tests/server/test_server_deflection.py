"""POST /api/indices with a process wrench (docs/serve.md, docs/elastostatics.md): the
deflections against `vam indices --process-wrench` on the same poses, one mode and all
eight, null where the program leaves the columns empty, and the refusals (no
elastostatics object in the served geometry, a malformed or out-of-bound wrench) as 400
naming the key while the server keeps serving.

Usage: test_server_deflection.py PATH_TO_VAM. Standard library only."""

import csv
import io
import os
import signal
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_support  # noqa: E402

VAM = sys.argv[1]
TALLY = server_support.Tally()
check = TALLY.check
request = server_support.request
HERE = os.path.dirname(os.path.abspath(__file__))
STIFF = os.path.join(HERE, "..", "..", "examples", "geometries", "tabletop_stiff.json")
WRENCH = [20.0, -5.0, 0.3]
# Poses of the table-top's workspace, one unreachable (its deflections do not exist).
POSES = [[5.0, 2.9, 10.0], [4.2, 0.25, 10.0], [7.65, 3.6, 10.0], [6.0, 4.0, -20.0], [50.0, 50.0, 0.0]]


def cli_deflections(mode):
    """[[dx, dy, dphi_deg] or None] per (pose, mode) row of `vam indices --process-wrench`."""
    modes = range(1, 9) if mode == 0 else [mode]
    text = "x,y,phi_deg,mode\n" + "".join(f"{x!r},{y!r},{p!r},{m}\n" for x, y, p in POSES for m in modes)
    out = subprocess.run([VAM, "indices", "--geometry", STIFF, "--process-wrench", ",".join(map(repr, WRENCH))],
                         input=text, capture_output=True, text=True, check=True).stdout
    rows = []
    for r in csv.DictReader(io.StringIO(out)):
        rows.append(None if r["dx"] == "" else [float(r["dx"]), float(r["dy"]), float(r["dphi_deg"])])
    return rows


def close(a, b):
    return all(abs(x - y) <= 1e-9 * max(1.0, abs(x), abs(y)) for x, y in zip(a, b))


def compare(base, mode):
    status, doc = request(base, "/api/indices", {"poses": POSES, "mode": mode, "process_wrench": WRENCH})
    if not check(status == 200 and "deflection" in doc, f"mode {mode}: {status} {str(doc)[:200]}"):
        return
    got = doc["deflection"] if mode != 0 else [d for per_pose in doc["deflection"] for d in per_pose]
    want = cli_deflections(mode)
    check(len(got) == len(want), f"mode {mode}: {len(got)} entries, the program gives {len(want)}")
    for i, (g, w) in enumerate(zip(got, want)):
        same = (g is None and w is None) or (g is not None and w is not None and close(g, w))
        check(same, f"mode {mode}, entry {i}: server {g}, program {w}")
    check(any(g is None for g in got) and any(g is not None for g in got),
          f"mode {mode}: both bounded and unbounded entries expected")


def main():
    proc, base = server_support.start_server(VAM, "--geometry", STIFF)
    try:
        compare(base, 0)
        compare(base, 3)
        status, doc = request(base, "/api/indices", {"poses": POSES[:1]})
        check(status == 200 and "deflection" not in doc, "no wrench, no deflections")
        for wrench, named in (([1, 2], "process_wrench"), ("1,2,3", "process_wrench"),
                              ([1, "a", 3], "process_wrench[1]"), ([1, 2, 1e10], "process_wrench[2]")):
            status, doc = request(base, "/api/indices", {"poses": POSES[:1], "process_wrench": wrench})
            check(status == 400 and named in str(doc.get("error", "")), f"wrench {wrench!r}: {status} {doc}")
        check(proc.poll() is None, "server alive after the bad bodies")
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=20)
    proc, base = server_support.start_server(VAM)  # the paper's geometry: no elastostatics object
    try:
        status, doc = request(base, "/api/indices", {"poses": POSES[:1], "process_wrench": WRENCH})
        check(status == 400 and "process_wrench" in doc.get("error", "") and "elastostatics" in doc.get("error", ""),
              f"no elastostatics object: {status} {doc}")
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=20)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
