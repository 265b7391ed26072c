#!/usr/bin/env bash
# Loading prepared roadmap files (docs/planner.md, "Loading"): the workload is generated
# here, never committed: the roadmap of the default settings from --samples 680000
# --seed 1 (the size of the default 10 s build, about 11.7 MB) and two forged files of
# equal poses with no edges and a right checksum (5 000 and 2 000 000 poses). Each file
# is loaded in processes of its own (LOADS of them, each taking the median of 3 loads);
# one JSON line per process (vam-roadmap-load-bench load).
# Usage: benchmarks/roadmap_load.sh BUILD_DIR [LOADS]
set -euo pipefail
bench="$1/benchmarks/vam-roadmap-load-bench"
loads="${2:-3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bench" build --samples 680000 --seed 1 --out "$work/default.rm"
"$bench" forge --poses 5000 --out "$work/equal-5k.rm"
"$bench" forge --poses 2000000 --out "$work/equal-2M.rm"
for f in default equal-5k equal-2M; do
  for ((i = 0; i < loads; ++i)); do
    extra=()
    [[ "$f" == default ]] && extra=(--query)
    "$bench" load "$work/$f.rm" --loads 3 "${extra[@]}"
  done
done
