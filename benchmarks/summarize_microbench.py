#!/usr/bin/env python3
"""Markdown table of vam_microbench's JSON output (--benchmark_format=json):
nanoseconds per item of each implementation and the speed-up over the reference.

    vam_microbench --benchmark_format=json > micro.json
    benchmarks/summarize_microbench.py micro.json
"""
import json
import sys


def main(path):
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        operation, workload, impl = b["run_name"].split("/")
        ns = 1e9 / b["items_per_second"]
        rows.setdefault((operation, workload), {})[impl] = ns
    ctx = data["context"]
    print(f"Host {ctx.get('host_name', '?')}, {ctx['num_cpus']} CPUs at {ctx['mhz_per_cpu']} MHz, "
          f"build {ctx.get('vam_build_type', '?')}, load average {ctx.get('load_avg', '?')}.\n")
    print("| operation | workload | implementation | ns per item | speed-up vs reference |")
    print("|---|---|---|---:|---:|")
    for (operation, workload), impls in rows.items():
        ref = impls.get("reference")
        for impl, ns in impls.items():
            ratio = f"{ref / ns:.1f}x" if ref and impl != "reference" else ""
            print(f"| {operation} | {workload} | {impl} | {ns:.1f} | {ratio} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
