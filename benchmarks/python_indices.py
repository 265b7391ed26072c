#!/usr/bin/env python3
"""What the Python bindings add: indices of 10^6 poses in all eight modes.

Times vam.Mechanism().indices on the grid of benchmarks/workload.hpp (side x side
nodes over the reachable box at phi = 17.5 deg, about a third unreachable) with 1 and
2 threads, runs vam_indices_bench (the same work in C++: one ModeEvaluator call per
pose, results written into arrays) with the same thread counts, checks both computed
the same numbers, and prints one JSON object with the times and their ratio.

    PYTHONPATH=build/python python3 benchmarks/python_indices.py --cpp build/benchmarks/vam_indices_bench
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np

import vam


def grid(mech, side, phi_deg):
    """The poses of vam::bench::grid_poses, bit for bit (x outer, y inner)."""
    lo_x, lo_y, hi_x, hi_y = mech.reachable_box(phi_deg)
    i = np.arange(side, dtype=np.float64)
    xs = lo_x + (hi_x - lo_x) * i / (side - 1)
    ys = lo_y + (hi_y - lo_y) * i / (side - 1)
    return np.repeat(xs, side), np.tile(ys, side)


def fixed_sum(values):
    """Sum in units of 2^-20 as an integer: independent of the order of summation."""
    return int(np.floor(values * 1048576.0).astype(np.int64).sum())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", help="path of vam_indices_bench (required unless --calls)")
    parser.add_argument("--calls", type=int, help="only call indices this many times on one thread, untimed "
                        "(for instruction counts under callgrind; compare with vam_indices_bench --repeat)")
    parser.add_argument("--side", type=int, default=1000, help="grid nodes per side (side^2 poses)")
    parser.add_argument("--repeat", type=int, default=5, help="timed runs (the minimum is reported)")
    args = parser.parse_args()

    mech = vam.Mechanism()
    phi_deg = 17.5
    x, y = grid(mech, args.side, phi_deg)
    if args.calls is not None:
        for _ in range(args.calls):
            mech.indices(x, y, phi_deg, threads=1)
        return 0
    if not args.cpp:
        parser.error("--cpp is required")
    report = {"benchmark": "indices_python", "poses": int(x.size), "modes": 8, "repeat": args.repeat, "runs": []}
    for threads in (1, 2):
        # Alternating the two sides spreads the load of a shared machine over both.
        seconds, cpp_seconds = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            r = mech.indices(x, y, phi_deg, threads=threads)
            seconds.append(time.perf_counter() - t0)
            cpp = json.loads(subprocess.run([args.cpp, "--side", str(args.side), "--repeat", "1",
                                             "--threads", str(threads)], check=True, capture_output=True,
                                            text=True).stdout)
            cpp_seconds.append(cpp["seconds_min"])
        same = (int(r["valid"].sum()) == cpp["valid"] and fixed_sum(r["inv_kappa"]) == cpp["sum_inv_kappa"]
                and fixed_sum(r["psi_deg"]) == cpp["sum_psi_deg"])
        if not same:
            print(f"python_indices: the module and {args.cpp} disagree", file=sys.stderr)
            return 1
        report["runs"].append({"threads": threads, "python_seconds": seconds, "python_seconds_min": min(seconds),
                               "cpp_seconds": cpp_seconds, "cpp_seconds_min": min(cpp_seconds),
                               "cpp_build_type": cpp["build_type"],
                               "ratio_min": min(seconds) / min(cpp_seconds)})
    print(json.dumps(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
