#!/usr/bin/env python3
"""Per mode and for the VAM, the share of the positions within deflection bounds, from
the deflection_phi.csv that `vam workspace --process-wrench ... --svg DIR` writes
(docs/elastostatics.md, "In the front ends"). Prints one JSON object.

    build/vam workspace --geometry examples/geometries/tabletop_stiff.json --table 2 \\
        --process-wrench 0,-20,0 --svg maps
    python3 benchmarks/deflection_shares.py maps/deflection_phi.csv --length-unit-m 0.05
"""

import argparse
import csv
import json
import sys
from collections import Counter


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", help="deflection_phi.csv")
    parser.add_argument("--length-unit-m", type=float, default=1.0, help="metres per geometry unit")
    parser.add_argument("--bounds-mm", default="0.2,0.5,1", help="deflection bounds, mm, comma-separated")
    args = parser.parse_args()
    with open(args.csv) as f:
        rows = list(csv.DictReader(f))
    mm = args.length_unit_m * 1e3
    # The positions where some mode's compliance is bounded (reachable, not singular in every mode).
    bounded = [r for r in rows if r["vam"] != ""]
    if not bounded:
        print("deflection_shares: no bounded position", file=sys.stderr)
        return 1
    choices = [f"am{n}" for n in range(1, 9)] + ["vam"]
    shares = {}
    for bound in (float(b) for b in args.bounds_mm.split(",")):
        shares[f"{bound:g}"] = {
            c: sum(1 for r in bounded if r[c] != "" and float(r[c]) * mm <= bound) / len(bounded) for c in choices
        }
    best = Counter(int(r["best_mode"]) for r in bounded)
    print(json.dumps({"positions": len(rows), "bounded_positions": len(bounded), "share_within_mm": shares,
                      "best_mode_positions": {str(n): best.get(n, 0) for n in range(1, 9)}}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
