"""Cost of the static torque criterion in Mechanism.indices: the same 200 000 seeded
poses on a massive geometry with gravity, without and with a torque limit (one thread,
best of five). Usage: PYTHONPATH=build/python python3 benchmarks/dynamics_validity.py"""

import time

import numpy as np

import vam

DYNAMICS = {"length_unit_m": 0.05, "proximal": {"mass": 0.25}, "distal": {"mass": 0.2},
            "platform": {"mass": 0.5}, "gravity": [0.0, -9.81]}


def main(n=200_000):
    rng = np.random.default_rng(1)
    x, y, phi = rng.uniform(3, 7, n), rng.uniform(1, 5, n), rng.uniform(-30, 50, n)
    for label, extra in (("no limit", {}), ("max_torque 1 N m", {"max_torque": 1.0})):
        mech = vam.Mechanism({"dynamics": {**DYNAMICS, **extra}})
        best = float("inf")
        for _ in range(5):
            t = time.perf_counter()
            r = mech.indices(x, y, phi, threads=1)
            best = min(best, time.perf_counter() - t)
        print(f"{label}: {best / n * 1e6:.3f} us per pose (8 modes), {int(r['valid'].sum())} valid pose-modes")


if __name__ == "__main__":
    main()
