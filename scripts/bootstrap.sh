#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (as root, or with sudo):
#   scripts/bootstrap.sh demo   install what is missing, build, plan the demonstration query
#   scripts/bootstrap.sh test   install what is missing (with test tools), build, run every test
# Environment: BUILD_DIR (default build), JOBS (default: number of cores),
#   VAM_CMAKE_ARGS (extra configure arguments, split on spaces).
# The demo needs only the runtime dependencies and builds only the `vam` program; the
# test path requires every optional part (VAM_BUILD_*=ON: a missing package is an error).
set -euo pipefail

# shellcheck source=scripts/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
what="${1:-demo}"
build_dir="${BUILD_DIR:-build}"

case "$what" in
  demo) scripts/install-deps.sh ;;
  test) scripts/install-deps.sh --tests ;;
  *) echo "usage: $0 demo|test" >&2; exit 2 ;;
esac
stage "dependencies ready"

read -r -a extra_args <<<"${VAM_CMAKE_ARGS:-}"
case "$what" in
  demo)
    cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${extra_args[@]}"
    cmake --build "$build_dir" -j "$jobs" --target vam
    ;;
  test)
    cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DVAM_BUILD_TESTS=ON -DVAM_BUILD_BENCHMARKS=ON -DVAM_BUILD_PYTHON=ON -DVAM_BUILD_SERVER=ON \
      "${extra_args[@]}"
    cmake --build "$build_dir" -j "$jobs"
    ;;
esac
stage "built in $build_dir"

case "$what" in
  demo)
    mkdir -p "$build_dir/demo"
    (cd "$build_dir/demo" && "../vam" plan)
    echo "wrote $build_dir/demo/plan.json and $build_dir/demo/plan.svg" >&2
    stage "demo planned"
    ;;
  test)
    VAM_REQUIRE_BROWSER=1 ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
    stage "tests passed"
    if [[ -x scripts/extra-checks.sh ]]; then
      # The planner-off check in this tree, reconfigured and then configured back: a tree
      # of its own would compile every library once more.
      NOPLANNER_BUILD_DIR="${NOPLANNER_BUILD_DIR:-$build_dir}" scripts/extra-checks.sh "$build_dir"
      stage "extra checks passed"
    fi
    ;;
esac
