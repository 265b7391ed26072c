#!/usr/bin/env python3
"""The forward kinematics of 10^6 readings through Python: Mechanism.forward_kinematics.

The workload is fixed: seeded random poses of P in [3, 7] x [1, 5] and phi in
[-40, 40] deg, kept where every leg is reachable, the modes 1..8 in turn, their
readings (degrees) by an inverse kinematics in numpy (docs/conventions.md sections 1-2);
the paper's mechanism, or --drive parallelogram. Each thread count is timed --repeat
times around the one call (arrays in, the dict of arrays out) and the fastest run is
reported, with the CPU time of all its threads, as one JSON object.

    PYTHONPATH=build/python python3 benchmarks/forward_python.py --repeat 5
"""

import argparse
import json
import time

import numpy as np

import vam

DELTA = np.array([(0, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 1, 1), (1, 1, 0), (1, 0, 1), (1, 1, 1)], dtype=bool)


def readings(geometry, n, seed):
    """modes (n,) and q (n, 3) in degrees of reachable seeded poses."""
    rng = np.random.default_rng(seed)
    a = np.array(geometry["base_points"])
    c = np.array(geometry["platform_points"])
    l1 = np.array(geometry["proximal_lengths"])
    l2 = np.array(geometry["distal_lengths"])
    s = np.array([1.0 if ch == "+" else -1.0 for ch in geometry["working_mode"]])
    m = 2 * n
    x, y, phi = rng.uniform(3, 7, m)[:, None], rng.uniform(1, 5, m)[:, None], np.radians(rng.uniform(-40, 40, m))[:, None]
    cx = x + np.cos(phi) * c[:, 0] - np.sin(phi) * c[:, 1]
    cy = y + np.sin(phi) * c[:, 0] + np.cos(phi) * c[:, 1]
    dx, dy = cx - a[:, 0], cy - a[:, 1]
    d = np.hypot(dx, dy)
    cos_g = (l1 ** 2 + d ** 2 - l2 ** 2) / (2 * l1 * d)
    keep = np.flatnonzero(np.all(np.abs(cos_g) < 1, axis=1))[:n]
    assert len(keep) == n, "too few reachable poses drawn"
    alpha = np.arctan2(dy, dx) + s * np.arccos(np.clip(cos_g, -1, 1))
    theta = np.arctan2(cy - a[:, 1] - l1 * np.sin(alpha), cx - a[:, 0] - l1 * np.cos(alpha))
    second = theta if geometry["drive"] == "parallelogram" else theta - alpha
    modes = np.arange(n) % 8 + 1
    q = np.degrees(np.where(DELTA[modes - 1], second[keep], alpha[keep]))
    return modes, q


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readings", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per thread count (the fastest is reported)")
    parser.add_argument("--drive", choices=("relative", "parallelogram"), default="relative")
    parser.add_argument("--seed", type=int, default=29)
    args = parser.parse_args()

    mech = vam.Mechanism({"drive": args.drive})
    modes, q = readings(mech.geometry, args.readings, args.seed)
    report = {"benchmark": "forward_python", "readings": args.readings, "drive": args.drive, "repeat": args.repeat,
              "target_s": 2.0, "runs": []}
    for threads in (1, 2):
        times, cpu = [], []
        for _ in range(args.repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            r = mech.forward_kinematics(modes, q, threads=threads)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        solutions = len(r["x"])
        # Every reading was drawn from a pose: each has at least that solution.
        assert np.all(np.diff(r["offsets"]) >= 1), "a reading drawn from a pose has no solution"
        # The CPU time of all threads: on a machine shared with other work the wall time
        # of two threads is near half of it only when both cores are free.
        report["runs"].append({"threads": threads, "seconds": min(times), "seconds_all": times,
                               "cpu_seconds": min(cpu),
                               "us_per_reading": min(times) / args.readings * 1e6, "solutions": solutions,
                               "solutions_per_reading": solutions / args.readings,
                               "near_singular_readings": int(np.count_nonzero(
                                   np.add.reduceat(r["near_singularity"], r["offsets"][:-1]) > 0))})
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
