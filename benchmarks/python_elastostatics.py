#!/usr/bin/env python3
"""What the Python bindings cost for elastostatics: mech.compliance and mech.deflection
of 10^6 poses in all eight modes.

The stiff table-top geometry (examples/geometries/tabletop_stiff.json), the poses a
side x side grid over its reachable box at phi = 10 deg (x outer, y inner; about a
third unreachable). Each call is timed --repeat times with 1 and 2 threads; one JSON
object with every time and the minimum is printed.

    PYTHONPATH=build/python python3 benchmarks/python_elastostatics.py
"""

import argparse
import json
import os
import sys
import time

import numpy as np

import vam
from python_indices import grid  # the same poses as the indices benchmark

HERE = os.path.dirname(os.path.abspath(__file__))
STIFF = os.path.join(HERE, "..", "examples", "geometries", "tabletop_stiff.json")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=1000, help="grid nodes per side (side^2 poses)")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs (the minimum is reported)")
    args = parser.parse_args()

    mech = vam.Mechanism(STIFF)
    phi_deg = 10.0
    x, y = grid(mech, args.side, phi_deg)
    wrench = (0.0, -20.0, 0.0)
    calls = {
        "compliance_all_modes": lambda threads: mech.compliance(x, y, phi_deg, 0, threads=threads),
        "compliance_one_mode": lambda threads: mech.compliance(x, y, phi_deg, 8, threads=threads),
        "deflection_all_modes": lambda threads: mech.deflection(x, y, phi_deg, 0, wrench, threads=threads),
    }
    report = {"benchmark": "elastostatics_python", "poses": int(x.size), "repeat": args.repeat, "runs": []}
    for name, call in calls.items():
        for threads in (1, 2):
            seconds = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                out = call(threads)
                seconds.append(time.perf_counter() - t0)
            finite = np.isfinite(out).all(axis=tuple(range(1, out.ndim)))
            if np.isnan(out).any() or not finite.any():
                print(f"python_elastostatics: {name} gave NaN or nothing finite", file=sys.stderr)
                return 1
            report["runs"].append({"call": name, "threads": threads, "seconds": seconds,
                                   "seconds_min": min(seconds), "bounded_poses": int(finite.sum()),
                                   "output_mb": out.nbytes / 1e6})
            del out
    print(json.dumps(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
