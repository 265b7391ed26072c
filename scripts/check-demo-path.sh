#!/usr/bin/env bash
# The README's first command must work with the runtime dependencies alone. This stage
# hides every test-only package from CMake, runs the demo path as a user would
# (scripts/bootstrap.sh demo, in its own build folder) and checks what it wrote; then it
# checks that asking for the tests without Catch2 stops with a clear error.
# Usage: scripts/check-demo-path.sh [BUILD_DIR]   (default build-demo-path)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build_dir="${1:-build-demo-path}"
start=$SECONDS

# Packages only tests, benchmarks and bindings use.
hidden=(Catch2 benchmark GTest pybind11 Python3 Python PythonInterp PythonLibs)
args=()
for p in "${hidden[@]}"; do args+=("-DCMAKE_DISABLE_FIND_PACKAGE_${p}=ON"); done

fail() { echo "check-demo-path: $*" >&2; exit 1; }

rm -rf "$build_dir"
VAM_CMAKE_ARGS="${args[*]}" BUILD_DIR="$build_dir" bash scripts/bootstrap.sh demo

plan="$build_dir/demo/plan.json"
svg="$build_dir/demo/plan.svg"
[[ -s "$plan" ]] || fail "$plan was not written"
[[ -s "$svg" ]] || fail "$svg was not written"
grep -q '"status": *"solved"' "$plan" || fail "$plan does not say \"status\": \"solved\""
switches="$(grep -o '"switches": *[0-9]*' "$plan" | head -n1 | grep -o '[0-9]*$' || true)"
[[ -n "$switches" && "$switches" -ge 1 ]] || fail "$plan: the demonstration needs a switch, got '${switches}'"
waypoints="$(grep -o '"mode": *[1-8]' "$plan" | wc -l)"
((waypoints >= 3)) || fail "$plan: expected at least 3 waypoints, got $waypoints"
grep -q '<svg' "$svg" && tail -c 64 "$svg" | grep -q '</svg>' || fail "$svg is not a complete SVG document"
# Only the program was built: no test, benchmark or binding target.
for t in tests/test_kinematics benchmarks/vam-bench benchmarks/vam_microbench; do
  [[ ! -e "$build_dir/$t" ]] || fail "the demo path built $t"
done

# Asked for explicitly, a missing test package is a configuration error that names it.
log="$build_dir/required-tests.log"
if cmake -S . -B "$build_dir/required-tests" -DVAM_BUILD_TESTS=ON "${args[@]}" >"$log" 2>&1; then
  fail "VAM_BUILD_TESTS=ON configured without Catch2"
fi
grep -q "VAM_BUILD_TESTS=ON but Catch2" "$log" || { cat "$log" >&2; fail "no clear error for a missing Catch2"; }
rm -rf "$build_dir/required-tests"

echo "check-demo-path: demo built and planned with test packages hidden ($switches switch(es), $waypoints waypoints) in $((SECONDS - start)) s" >&2
