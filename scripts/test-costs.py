#!/usr/bin/env python3
"""Writes tests/test_costs.cmake: a ctest COST for every test that took at least MIN
seconds in any of the given trees, so that `ctest -j` starts the long tests first.

ctest orders a parallel run by the times it recorded in
BUILD/Testing/Temporary/CTestCostData.txt, but CMake 3.25 cannot read back a name with
a space in it (every Catch2 test case here), and a fresh tree has no such file: without
COST the long tests start in registration order, and a run can end on one of them.

Usage: scripts/test-costs.py [--min SECONDS] BUILD_DIR...   (e.g. build build-asan)
"""
import argparse
import pathlib

root = pathlib.Path(__file__).resolve().parent.parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--min", type=float, default=4.0, help="leave out tests faster than this (s)")
parser.add_argument("trees", nargs="+")
args = parser.parse_args()

costs = {}
for tree in args.trees:
    for line in (pathlib.Path(tree) / "Testing/Temporary/CTestCostData.txt").read_text().splitlines():
        if line == "---":
            break
        name, _runs, cost = line.rsplit(" ", 2)
        costs[name] = max(costs.get(name, 0.0), float(cost))

lines = [
    "# ctest COST (seconds, the most of any tree it was measured in) of the long tests, read",
    "# by ctest after the test registrations (tests/CMakeLists.txt), so that `ctest -j` starts",
    "# them first. A name that matches no test of the tree is ignored. Written by",
    "# scripts/test-costs.py from the CTestCostData.txt of a .ci/run; re-run it when the long",
    "# tests change.",
]
for name, cost in sorted(costs.items(), key=lambda kv: (-kv[1], kv[0])):
    if cost >= args.min:
        assert "]=]" not in name
        lines.append(f"set_tests_properties([=[{name}]=] PROPERTIES COST {cost:.0f})")
(root / "tests/test_costs.cmake").write_text("\n".join(lines) + "\n")
print(f"tests/test_costs.cmake: {len(lines) - 5} tests")
