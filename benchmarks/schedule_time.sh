#!/usr/bin/env bash
# The mode choice by time (vam plan --along FILE --schedule time) on paths of N poses:
# a committed workload generated here, laps of a closed loop in the middle of the
# workspace (x = 5 + 0.35 cos t, y = 2.9 + 0.25 sin t, phi = 12 + 4 sin 2t degrees,
# 25 poses a lap), valid in several modes all along. One JSON line per N: wall time,
# peak RSS, the runs the search timed and the durations (docs/dynamics.md).
# Usage: benchmarks/schedule_time.sh VAM [N...]   (default N: 25 50 100 400)
set -euo pipefail
vam="$1"
shift
sizes=("$@")
[[ ${#sizes[@]} -gt 0 ]] || sizes=(25 50 100 400)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for n in "${sizes[@]}"; do
  awk -v n="$n" 'BEGIN { print "x,y,phi_deg"; pi = atan2(0, -1);
    for (k = 0; k < n; ++k) { t = 2 * pi * k / 25;
      printf "%.6f,%.6f,%.6f\n", 5 + 0.35 * cos(t), 2.9 + 0.25 * sin(t), 12 + 4 * sin(2 * t) } }' >"$work/loop$n.csv"
  /usr/bin/time -f "%e %M" -o "$work/time" "$vam" plan --along "$work/loop$n.csv" --schedule time \
    --out "$work/plan$n.json" --quiet
  read -r wall rss <"$work/time"
  python3 - "$n" "$wall" "$rss" "$work/plan$n.json" <<'PY'
import json, sys
n, wall, rss, path = sys.argv[1:]
s = json.load(open(path))["schedule"]
print(json.dumps({"poses": int(n), "wall_s": float(wall), "peak_rss_kb": int(rss), "runs_timed": s.get("runs_timed"),
                  "duration_s": s["duration_s"], "default_duration_s": s["default_duration_s"]}))
PY
done
