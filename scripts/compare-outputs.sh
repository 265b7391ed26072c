#!/usr/bin/env bash
# Checks that two builds of the vam program write the same outputs: every committed
# planning query (benchmarks/queries/, 32 + 16 with scenes) planned under an iteration
# budget with a fixed seed, with its trajectory CSV and plan.svg; a given pose path's plan
# (vam plan --along) with its trajectory, pictures and page; the workspace tables
# (JSON and text) and their SVG maps; vam indices over a grid of poses in all modes.
# Files are compared byte for byte, except the wall-clock figures (plan.json's
# time_to_first_s and planning_time_s, "first solution after X s" and "(X s)" in messages, progress percentages), which
# are dropped before comparing.
# Usage: scripts/compare-outputs.sh OLD_VAM NEW_VAM [WORK_DIR]
# Exit status 0 when every output is identical; 1 with the differing files listed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
old="$(realpath "${1:?usage: $0 OLD_VAM NEW_VAM [WORK_DIR]}")"
new="$(realpath "${2:?usage: $0 OLD_VAM NEW_VAM [WORK_DIR]}")"
work="${3:-$(mktemp -d)}"
mkdir -p "$work/old" "$work/new"
start=$SECONDS

run_both() {  # run_both NAME ARGS...: runs `vam ARGS` in both folders
  local name="$1"
  shift
  for side in old new; do
    local bin="$old"
    [[ "$side" == new ]] && bin="$new"
    (cd "$work/$side" && "$bin" "$@" > "$name.stdout" 2> "$name.stderr"; echo $? > "$name.status") || true
  done
}

# Planning queries: ids, start, goal (and the scene for the scene queries).
while IFS=, read -r id _class sx sy sphi gx gy gphi _rest; do
  [[ "$id" == id ]] && continue
  run_both "$id" plan --start "$sx,$sy,$sphi" --goal "$gx,$gy,$gphi" --iterations 300 --seed 7 \
    --out "$id.json" --svg "$id.svg" --trajectory "$id.csv"
done < "$here/benchmarks/queries/queries.csv"
while IFS=, read -r id _class scene sx sy sphi gx gy gphi _rest; do
  [[ "$id" == id ]] && continue
  run_both "$id" plan --scene "$here/examples/scenes/$scene.json" --start "$sx,$sy,$sphi" --goal "$gx,$gy,$gphi" \
    --iterations 300 --seed 7 --out "$id.json" --svg "$id.svg"
done < "$here/benchmarks/queries/scene_queries.csv"
run_both demo plan --iterations 300 --seed 3 --out demo.json
# A given pose path (no search: it runs in a planner-off tree too), timed, rescheduled by
# time, with its pictures.
for side in old new; do
  printf 'x,y,phi_deg\n4.2,0.25,10\n5.925,1.925,10\n6.8,2.9,0\n7.65,3.6,10\n' > "$work/$side/along_poses.csv"
done
run_both along plan --along along_poses.csv --schedule time --out along.json --svg along.svg --trajectory along.csv \
  --animate along.html

# The workspace tables and maps (a coarser grid than the default, the same code).
for side in old new; do mkdir -p "$work/$side/maps"; done
run_both workspace workspace --grid 201 --phi-step 2 --json workspace.json --svg maps

# Indices of a grid of poses in all modes, with and without a scene.
{
  echo "x,y,phi_deg,mode"
  for x in 2 3.5 5 6.5 8; do for y in 0.5 1.5 2.9 4 5.5; do for phi in -20 0 17.5 40; do echo "$x,$y,$phi,0"; done; done; done
} > "$work/poses.csv"
for side in old new; do cp "$work/poses.csv" "$work/$side/poses.csv"; done
run_both indices indices --input poses.csv
run_both indices_scene indices --input poses.csv --scene "$here/examples/scenes/pegs.json"

# plan.json without its wall-clock fields.
python3 - "$work" <<'PY'
import json, pathlib, re, sys
work = pathlib.Path(sys.argv[1])
for side in ("old", "new"):
    for f in (work / side).glob("*.json"):
        try:
            doc = json.loads(f.read_text())
        except ValueError:
            continue
        if isinstance(doc, dict) and "status" in doc:
            for key in ("time_to_first_s", "planning_time_s"):
                doc.pop(key, None)
            f.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    # The summary lines' wall-clock figures.
    for f in list((work / side).glob("*.stdout")) + list((work / side).glob("*.stderr")):
        text = re.sub(r"(first solution after|in) [0-9.e+-]+ s\b", r"\1 T s", f.read_text())
        text = re.sub(r"\([0-9.e+-]+ s\)", "(T s)", text)
        text = re.sub(r"(\d+% )*\d+%", "N%", text)  # progress, printed as time passes
        f.write_text(text)
PY

differ=()
count=0
while IFS= read -r -d '' f; do
  rel="${f#"$work/old/"}"
  count=$((count + 1))
  if ! cmp -s "$f" "$work/new/$rel"; then differ+=("$rel"); fi
done < <(find "$work/old" -type f -print0)
missing=$(cd "$work/new" && find . -type f | while read -r f; do [[ -e "$work/old/$f" ]] || echo "$f"; done)

if ((${#differ[@]} > 0)) || [[ -n "$missing" ]]; then
  echo "compare-outputs: ${#differ[@]} of $count outputs differ: ${differ[*]} ${missing:+; only in new: $missing}" >&2
  echo "compare-outputs: the outputs are in $work" >&2
  exit 1
fi
echo "compare-outputs: all $count outputs identical ($((SECONDS - start)) s; in $work)" >&2
