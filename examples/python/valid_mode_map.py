#!/usr/bin/env python3
"""How many actuating modes are valid at each position, and a plan that switches modes.

Maps the number of the eight actuating modes in which each position of the platform
is valid (kappa_F^-1 > 0.15 and psi < 75 deg) at one orientation, with one vectorised
call, then plans the demonstration query of `vam plan` and draws the path over the
map, coloured by mode, with its switches marked. Writes valid_modes.png.

    PYTHONPATH=build/python python3 examples/python/valid_mode_map.py --out .
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only: runs on machines without a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vam  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=".", help="folder for valid_modes.png")
    parser.add_argument("--grid", type=int, default=300, help="positions along each side")
    args = parser.parse_args()

    mech = vam.Mechanism()
    start, goal = vam.demonstration_query()
    phi = start[2]  # the query keeps its orientation near this one

    # Every position of the reachable box at once: arrays in, arrays out.
    x_lo, y_lo, x_hi, y_hi = mech.reachable_box()
    x = np.linspace(x_lo, x_hi, args.grid)
    y = np.linspace(y_lo, y_hi, args.grid)
    r = mech.indices(x[np.newaxis, :], y[:, np.newaxis], phi)  # shapes (ny, nx) and (ny, nx, 8)
    count = np.where(r["reachable"], r["valid"].sum(axis=-1), np.nan)

    plan = vam.plan(iterations=1000, seed=1)
    print(f"demonstration query: {plan['status']}, cost {plan['cost']:.4f}, length {plan['length']:.4f}, "
          f"{plan['switches']} switch(es), {plan['clutch_changes']} clutch change(s)")

    fig, ax = plt.subplots(figsize=(7, 6))
    cmap = plt.get_cmap("viridis", 9)
    image = ax.imshow(count, origin="lower", extent=(x_lo, x_hi, y_lo, y_hi), cmap=cmap, vmin=-0.5, vmax=8.5)
    fig.colorbar(image, ax=ax, ticks=range(9), label="valid actuating modes")
    w = plan["waypoints"]
    # The colours of plan.svg and every picture of the vam program: one per mode.
    colours = lambda mode: vam.mode_colours[mode - 1]  # noqa: E731
    for a, b in zip(w, w[1:]):
        if a["mode"] == b["mode"]:
            ax.plot([a["x"], b["x"]], [a["y"], b["y"]], color=colours(a["mode"]), lw=2.5)
        else:
            ax.plot(a["x"], a["y"], "o", ms=9, mfc="white", mec="black")
            ax.annotate(f"{a['mode']} -> {b['mode']}", (a["x"], a["y"]), xytext=(-58, 6), textcoords="offset points")
    for mode in sorted({p["mode"] for p in w}):
        ax.plot([], [], color=colours(mode), lw=2.5, label=f"mode {mode}")
    ax.plot(*start[:2], "s", color="black", label="start")
    ax.plot(*goal[:2], "*", ms=12, color="black", label="goal")
    ax.legend(loc="upper right")
    ax.set(xlabel="x", ylabel="y", aspect="equal",
           title=f"Valid actuating modes at phi = {phi:g} deg, and the demonstration plan")
    out = pathlib.Path(args.out) / "valid_modes.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
