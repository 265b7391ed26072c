#!/usr/bin/env bash
# The screenshots of the pictures in docs/images, regenerated from the program:
#   scripts/picture-screenshots.sh [VAM] [OUT_DIR]
# VAM: the program (default build/apps/vam); OUT_DIR: where the PNGs go (default
# docs/images). Runs the documented commands (docs/dynamics.md "Torque plots" and
# "Payload capacity") in a temporary folder and photographs each SVG, and the
# --animate page after a second of playback, in headless Chromium.
set -euo pipefail

source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
vam="$(realpath "${1:-$source_dir/build/apps/vam}")"
out="$(realpath -m "${2:-$source_dir/docs/images}")"
chromium="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$chromium" ]]; then
  echo "picture-screenshots: chromium is not installed" >&2
  exit 1
fi
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

geometries="$source_dir/examples/geometries"
"$vam" plan --geometry "$geometries/tabletop.json" --start 3.151,5.142,13.8 --goal 2.088,1.791,24.9 \
  --iterations 300 --out plan.json --svg plan.svg --trajectory t.csv --animate animate.html >/dev/null
"$vam" workspace --table 2 --grid 201 --geometry "$geometries/tabletop_upright.json" --svg maps >/dev/null

shot() {  # shot FILE PNG WIDTH HEIGHT [extra chromium flags]
  local file="$1" png="$2" width="$3" height="$4"
  shift 4
  "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --hide-scrollbars --user-data-dir="$work/profile" \
    --window-size="$width,$height" --screenshot="$out/$png" "$@" "file://$work/$file" >/dev/null 2>&1
  echo "wrote $out/$png"
}
shot plan-torques.svg pictures-plan-torques.png 900 380
shot plan.svg pictures-plan.png 890 560
shot maps/payload_vam.svg pictures-payload-vam.png 800 540
shot maps/payload_am1.svg pictures-payload-am1.png 800 540
shot animate.html pictures-animate.png 900 1100 --virtual-time-budget=1000
