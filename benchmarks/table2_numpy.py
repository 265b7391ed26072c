#!/usr/bin/python3
"""Table 2 of the paper (phi = 17.5 deg) in vectorised numpy: the same maths as
`vam workspace --table 2` (docs/conventions.md sections 1-4: inverse kinematics, kappa_F^-1 of J and
of A by the division-free formula, psi by vectors, the three criteria of each mode on
the same grid), so that the speed ratio is measured, not quoted.

Runs both, checks that they agree, and prints one JSON object:
  /usr/bin/python3 benchmarks/table2_numpy.py --vam build/vam [--grid 801]
Needs numpy (Debian's python3-numpy; the pyenv python3 on PATH has none).
"""

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

S3 = math.sqrt(3.0)
BASE = np.array([[0.0, 0.0], [10.0, 0.0], [5.0, 5.0 * S3]])
PLATFORM = np.array([[-2.5, -5.0 / (2.0 * S3)], [2.5, -5.0 / (2.0 * S3)], [0.0, 5.0 / S3]])
L1 = L2 = 3.0
RHO = float(np.mean(np.linalg.norm(PLATFORM, axis=1)))
# Table 1: mode n -> the legs driving delta (bit i: leg i + 1).
MODE_MASKS = [0b000, 0b100, 0b010, 0b001, 0b110, 0b011, 0b101, 0b111]


def grid_nodes(phi, n):
    """PositionGrid::covering(Mechanism::reachable_box(phi), n)."""
    c, s = math.cos(phi), math.sin(phi)
    rot = PLATFORM @ np.array([[c, s], [-s, c]])
    centres = BASE - rot
    lo = np.max(centres - (L1 + L2), axis=0)
    hi = np.min(centres + (L1 + L2), axis=0)
    extent = hi - lo
    step = extent.max() / (n - 1)
    counts = [max(2, 1 + math.ceil(e / step - 1e-9)) for e in extent]
    origin = 0.5 * (lo + hi) - 0.5 * step * (np.array(counts) - 1)
    xs = origin[0] + step * np.arange(counts[0])
    ys = origin[1] + step * np.arange(counts[1])
    x, y = np.meshgrid(xs, ys)
    return x.ravel(), y.ravel()


def cross(ax, ay, bx, by):
    return ax * by - ay * bx


def criteria(x, y, phi, min_inv_kappa=0.15, max_psi_deg=75.0, length_a=8.0):
    """Per pose, bit n-1 of each of psi, kappa_J, kappa_A set when it holds in mode n."""
    c, s = math.cos(phi), math.sin(phi)
    px, py = x, y
    reach = np.ones(x.shape, dtype=bool)
    legs = []
    for i in range(3):
        cx = px + c * PLATFORM[i, 0] - s * PLATFORM[i, 1]
        cy = py + s * PLATFORM[i, 0] + c * PLATFORM[i, 1]
        vx, vy = cx - BASE[i, 0], cy - BASE[i, 1]
        r2 = vx * vx + vy * vy
        r = np.sqrt(r2)
        reach &= (r > abs(L1 - L2)) & (r <= L1 + L2) & (r > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = 0.5 * (L1 * L1 - L2 * L2 + r2) / r2
            h = np.sqrt(np.maximum(0.0, L1 * L1 / r2 - t * t))  # working mode "+"
        bx = BASE[i, 0] + t * vx - h * vy
        by = BASE[i, 1] + t * vy + h * vx
        # Force lines (Eq. 5): alpha-driven along C - B, delta-driven (relative) along C - A.
        d = [(cx - bx, cy - by), (vx, vy)]
        ccx, ccy = cx - px, cy - py
        m = [cross(dx, dy, ccx, ccy) * -1.0 for dx, dy in d]  # d x (p - c)
        bii = cross(bx - BASE[i, 0], by - BASE[i, 1], cx - bx, cy - by)
        legs.append({"d": d, "m": m, "c": (ccx, ccy), "s2": bii * bii})
    cos_max = math.cos(math.radians(max_psi_deg))
    out = {k: np.zeros(x.shape, dtype=np.uint8) for k in ("psi", "kappa_J", "kappa_A")}
    for n, mask in enumerate(MODE_MASKS):
        a = [(mask >> i) & 1 for i in range(3)]
        dx = [legs[i]["d"][a[i]][0] for i in range(3)]
        dy = [legs[i]["d"][a[i]][1] for i in range(3)]
        mm = [legs[i]["m"][a[i]] for i in range(3)]
        # psi: C_i turns about where the other two force lines meet (docs/conventions.md section 3).
        worst = np.ones(x.shape)
        for i in range(3):
            j, k = (i + 1) % 3, (i + 2) % 3
            det = cross(dx[j], dy[j], dx[k], dy[k])
            ux = mm[k] * dx[j] - mm[j] * dx[k]
            uy = mm[k] * dy[j] - mm[j] * dy[k]
            ccx, ccy = legs[i]["c"]
            wx, wy = det * ccx - ux, det * ccy - uy
            w2 = wx * wx + wy * wy
            moves = w2 > 1e-24 * (det * det * (ccx * ccx + ccy * ccy) + ux * ux + uy * uy)
            cr = cross(dx[i], dy[i], wx, wy)
            with np.errstate(divide="ignore", invalid="ignore"):
                cos2 = np.where(moves, cr * cr / ((dx[i] ** 2 + dy[i] ** 2) * w2), 0.0)
            worst = np.minimum(worst, cos2)
        out["psi"] |= ((reach & (np.sqrt(worst) > cos_max)).astype(np.uint8) << n)
        # kappa_F^-1 without dividing by B_ii or det A (docs/conventions.md section 3).
        for key, length, use_b in (("kappa_J", RHO, True), ("kappa_A", length_a, False)):
            rows = [np.stack([length * dx[i], length * dy[i], mm[i]], axis=-1) for i in range(3)]
            s2 = [legs[i]["s2"] if use_b else np.ones(x.shape) for i in range(3)]
            det_a = np.einsum("ij,ij->i", rows[0], np.cross(rows[1], rows[2]))
            d1 = sum(np.einsum("ij,ij->i", rows[i], rows[i]) * s2[(i + 1) % 3] * s2[(i + 2) % 3] for i in range(3))
            d2 = sum(s2[i] * np.sum(np.cross(rows[(i + 1) % 3], rows[(i + 2) % 3]) ** 2, axis=-1) for i in range(3))
            num = 9.0 * det_a * det_a * s2[0] * s2[1] * s2[2]
            den = d1 * d2
            with np.errstate(divide="ignore", invalid="ignore"):
                ik = np.where((num > 0) & (den > 0), np.minimum(1.0, np.sqrt(num / den)), 0.0)
            out[key] |= ((reach & (ik > min_inv_kappa)).astype(np.uint8) << n)
    return out


def table2(grid, phi_deg=17.5, chunk=200_000):
    phi = math.radians(phi_deg)
    x, y = grid_nodes(phi, grid)
    bits = {k: [] for k in ("psi", "kappa_J", "kappa_A")}
    for start in range(0, x.size, chunk):
        part = criteria(x[start:start + chunk], y[start:start + chunk], phi)
        for k in bits:
            bits[k].append(part[k])
    ratios = {}
    for k, parts in bits.items():
        b = np.concatenate(parts)
        any_mode = np.count_nonzero(b)
        ratios[k] = {str(n + 1): 100.0 * np.count_nonzero(b & (1 << n)) / any_mode for n in range(8)}
    return ratios, x.size


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vam", required=True, help="the vam program")
    ap.add_argument("--grid", type=int, default=801)
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs of each")
    args = ap.parse_args()

    # Wall time and processor time (user + system) of each, best of --repeat runs: on a
    # machine shared with other work the processor times are the steadier figures.
    numpy_s = numpy_cpu = math.inf
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        ratios, nodes = table2(args.grid)
        numpy_s = min(numpy_s, time.perf_counter() - t0)
        numpy_cpu = min(numpy_cpu, time.process_time() - c0)

    vam_s = vam_cpu = math.inf
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "t2.json")
        for _ in range(args.repeat):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run([args.vam, "workspace", "--table", "2", "--grid", str(args.grid), "--json", out],
                           check=True, stdout=subprocess.DEVNULL)
            vam_s = min(vam_s, time.perf_counter() - t0)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            vam_cpu = min(vam_cpu, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime))
        with open(out) as f:
            vam = json.load(f)["table2"]
    diff = max(abs(vam[k][n] - ratios[k][n]) for k in ratios for n in ratios[k])
    print(json.dumps({"grid": args.grid, "nodes": nodes, "numpy_seconds": numpy_s,
                      "vam_seconds_whole_process": vam_s, "ratio": numpy_s / vam_s,
                      "numpy_cpu_seconds": numpy_cpu, "vam_cpu_seconds_whole_process": vam_cpu,
                      "cpu_ratio": numpy_cpu / vam_cpu, "load_average": os.getloadavg()[0],
                      "max_ratio_difference_percent_points": diff, "numpy": np.__version__}, indent=2))
    return 0 if diff < 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
