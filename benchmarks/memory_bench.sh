#!/usr/bin/env bash
# Peak resident memory and cost of `vam plan` over time budgets, on the demonstration
# query and every committed query (benchmarks/queries/queries.csv), one process per run
# measured by GNU time (%M). Writes CSV to stdout:
#   query,time_s,seed,exit,cost,peak_rss_mb,planner_memory_mb
# Usage: benchmarks/memory_bench.sh VAM_PROGRAM "1 60" [JOBS] [extra vam plan options...]
# (BENCHMARKS.md: "Memory of long runs" quotes its output.)
set -euo pipefail
vam="${1:?usage: $0 VAM_PROGRAM \"TIMES\" [JOBS] [options]}"
times="${2:-1 60}"
jobs="${3:-1}"
shift $(($# < 3 ? $# : 3))
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
command -v /usr/bin/time >/dev/null || { echo "memory_bench: needs GNU time (Debian: time)" >&2; exit 3; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# One line per run: name and vam plan arguments.
{
  echo "demo"
  tail -n +2 "$here/queries/queries.csv" | while IFS=, read -r id cls sx sy sp gx gy gp rest; do
    echo "$id --start $sx,$sy,$sp --goal $gx,$gy,$gp"
  done
} >"$work/queries"

run() {  # name time args...
  local name="$1" t="$2"; shift 2
  local out="$work/$name-$t.json" rss="$work/$name-$t.rss"
  set +e
  /usr/bin/time -f %M -o "$rss" "$vam" plan "$@" --time "$t" --seed 1 --out "$out" >/dev/null 2>"$work/$name-$t.err"
  local rc=$?
  set -e
  local cost mem pruned
  cost="$(grep -o '"cost": *[-0-9.e+]*' "$out" 2>/dev/null | head -n1 | sed 's/.*: *//')"
  mem="$(grep -o '"planner_memory_mb": *[-0-9.e+]*' "$out" 2>/dev/null | head -n1 | sed 's/.*: *//')"
  echo "$name,$t,1,$rc,${cost:-},$(tail -n 1 "$rss" | awk '{printf "%.1f", $1 / 1024}'),${mem:-}"
}
export -f run
export vam work

echo "query,time_s,seed,exit,cost,peak_rss_mb,planner_memory_mb"
for t in $times; do
  # (no trailing blank: xargs -L would join the next line to it)
  while read -r name args; do
    echo "$name $t${args:+ $args}"
  done <"$work/queries"
done | xargs -P "$jobs" -L 1 bash -c 'run "$@" '"$*" _
