#!/usr/bin/env bash
# Checks run after the main tests (scripts/bootstrap.sh test passes its build folder):
#   1. a second tree built with -DVAM_SANITIZE=ON (ASan + UBSan, no recovery), whose
#      whole test suite must pass with no sanitizer report;
#   2. a third tree with clang's libFuzzer targets, built without unity batches or
#      precompiled headers (so a missing include fails there), each run for a bounded
#      time on its committed seed corpus (fuzz/corpus/<target>/);
#   3. a tree without the planner (-DVAM_BUILD_PLANNER=OFF, so no OMPL) with its tests,
#      plus vam_header_check (every public header compiled on its own): with
#      NOPLANNER_BUILD_DIR=BUILD_DIR (scripts/bootstrap.sh test) the main tree,
#      reconfigured so and then back, else a tree of its own at -O1.
# Every stage prints its time. docs/robustness.md explains the choices.
# Usage: scripts/extra-checks.sh BUILD_DIR
# Environment: JOBS (default: number of cores), FUZZ_SECONDS per target (default 10),
#   ASAN_BUILD_DIR / FUZZ_BUILD_DIR / NOPLANNER_BUILD_DIR (default BUILD_DIR-asan /
#   BUILD_DIR-fuzz / BUILD_DIR-noplanner),
#   VAM_SKIP_SANITIZE=1 / VAM_SKIP_FUZZ=1 / VAM_SKIP_NOPLANNER=1 to leave a stage out,
#   VAM_LEAVE_NOPLANNER=1 to leave the main tree without the planner (.ci/run, whose
#   tree is thrown away) instead of configuring it back.
set -euo pipefail

STAGE_PREFIX="[extra-checks] "
# shellcheck source=scripts/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
main_build="${1:?usage: $0 BUILD_DIR}"
asan_dir="${ASAN_BUILD_DIR:-${main_build}-asan}"
fuzz_dir="${FUZZ_BUILD_DIR:-${main_build}-fuzz}"
noplanner_dir="${NOPLANNER_BUILD_DIR:-${main_build}-noplanner}"
fuzz_seconds="${FUZZ_SECONDS:-10}"

total_start=$SECONDS

# A sanitizer report must never pass for one of vam's own exit statuses (1 is "I/O
# failure"), so reports exit with 86. Leak checking stays on, with one suppression for
# a leak inside OMPL 1.5.2 (scripts/lsan-suppressions.txt, which says why it matches with
# the fast unwinder too; the slow one cost 30 % of the stage's time).
export ASAN_OPTIONS="exitcode=86:detect_leaks=1:malloc_context_size=20:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
export LSAN_OPTIONS="suppressions=$here/scripts/lsan-suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="exitcode=86:print_stacktrace=1:halt_on_error=1"

if [[ "${VAM_SKIP_SANITIZE:-0}" != 1 ]]; then
  # -O1 -g1: the sanitizers' usual optimisation with line tables for their reports,
  # about half the compile time of -O2 -g. The numerical core (collision, dynamics,
  # kinematics, timing: VAM_OPTIMISED_MODULES, cmake/VamTargetOptions.cmake) at -O2 and
  # without ASan's use-after-scope check, every other check kept: `vam plan --objective
  # duration` on tabletop_upright.json took 78 s of CPU time with everything at -O1, 46 s
  # with that core at -O2, 18 s without the check there (1.8 s in the main tree).
  cmake -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
    "-DVAM_OPTIMISED_MODULES=collision;dynamics;kinematics;trajectory" -DVAM_SANITIZE=ON -DVAM_BUILD_TESTS=ON -DVAM_BUILD_BENCHMARKS=OFF -DVAM_BUILD_PYTHON=OFF -DVAM_BUILD_SERVER=OFF >/dev/null
  cmake --build "$asan_dir" -j "$jobs"
  stage "sanitizer build (ASan + UBSan) in $asan_dir"
  # The sweeps (test cases tagged [sweep]) run in the main tree only: tests/CMakeLists.txt
  # leaves them out of this tree; docs/robustness.md says which and why.
  ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs"
  stage "test suite passed under ASan + UBSan"
fi

if [[ "${VAM_SKIP_FUZZ:-0}" != 1 ]]; then
  clang=""
  for c in clang++-14 clang++; do
    if command -v "$c" >/dev/null; then clang="$c"; break; fi
  done
  if [[ -z "$clang" ]] || ! compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; then
    # libFuzzer ships with clang's runtime libraries (Debian: libclang-rt-14-dev).
    SUDO=""
    if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang-14 libclang-rt-14-dev \
      || { DEBIAN_FRONTEND=noninteractive $SUDO apt-get update -q &&
           DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang-14 libclang-rt-14-dev; }
    clang=clang++-14
    stage "installed clang-14 and libFuzzer"
  fi
  # With the planner where OMPL is found (fuzz_roadmap needs it; only the targets built
  # below compile it), else without.
  # -O1 -g1 as in the sanitizer tree (shorter compiles than -O2 -g, with line tables for
  # the reports). One translation unit per source and no precompiled headers: the other
  # trees batch sources and precompile headers, which can hide a missing include; this
  # one compiles every library the fuzzers link (kinematics, io, path, trajectory,
  # planner) on its own includes, at about 250 s of CPU instead of 95 s of wall time.
  fuzz_config=(-S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
    -DVAM_UNITY_BUILD=OFF -DVAM_PRECOMPILED_HEADERS=OFF
    -DVAM_BUILD_FUZZERS=ON -DVAM_BUILD_TESTS=OFF
    -DVAM_BUILD_EXAMPLES=OFF -DVAM_BUILD_BENCHMARKS=OFF -DVAM_BUILD_PYTHON=OFF -DVAM_BUILD_SERVER=OFF)
  CXX="$clang" cmake "${fuzz_config[@]}" -DVAM_BUILD_PLANNER=ON >/dev/null 2>&1 ||
    CXX="$clang" cmake "${fuzz_config[@]}" -DVAM_BUILD_PLANNER=OFF >/dev/null
  targets=()
  for src in fuzz/fuzz_*.cpp; do
    name="$(basename "$src" .cpp)"
    if [[ "$name" == fuzz_roadmap ]] && ! grep -q '^VAM_BUILD_PLANNER:BOOL=ON' "$fuzz_dir/CMakeCache.txt"; then
      echo "extra-checks: no OMPL, so no planner: $name is not built" >&2
      continue
    fi
    targets+=("$name")
  done
  cmake --build "$fuzz_dir" -j "$jobs" --target "${targets[@]}"
  stage "fuzzers built with $clang in $fuzz_dir: ${targets[*]}"
  mkdir -p "$fuzz_dir/artifacts"
  # fuzz_one TARGET: runs TARGET for $fuzz_seconds on its committed seed corpus, its status
  # to $fuzz_dir/TARGET.status. New inputs go to a scratch folder first on the command
  # line, so the committed seeds are only read; a crashing input is saved under
  # $fuzz_dir/artifacts/.
  fuzz_one() {
    local t="$1" work="$fuzz_dir/corpus-work/$1" dict=() status=0
    mkdir -p "$work"
    # A target's dictionary (fuzz/dict/): its tokens, keys and the readers' limits.
    [[ -f "fuzz/dict/$t.dict" ]] && dict=(-dict="fuzz/dict/$t.dict")
    "$fuzz_dir/fuzz/$t" "${dict[@]}" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$fuzz_dir/artifacts/$t-" "$work" "fuzz/corpus/$t" >"$fuzz_dir/$t.log" 2>&1 || status=$?
    echo "$status" >"$fuzz_dir/$t.status"
  }
  # A fuzzer is one process on one core: $jobs of them run at a time.
  running=0
  for t in "${targets[@]}"; do
    if (( running >= jobs )); then wait -n || true; running=$((running - 1)); fi
    fuzz_one "$t" &
    running=$((running + 1))
  done
  wait
  for t in "${targets[@]}"; do
    if [[ "$(cat "$fuzz_dir/$t.status")" != 0 ]]; then
      tail -n 60 "$fuzz_dir/$t.log" >&2
      echo "extra-checks: $t failed; the input is in $fuzz_dir/artifacts/ (reproduce: $fuzz_dir/fuzz/$t FILE)" >&2
      exit 1
    fi
    runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$fuzz_dir/$t.log" | grep -o '[0-9]*$' || echo '?')"
    echo "extra-checks: fuzzed $t for ${fuzz_seconds} s: $runs inputs, no failure" >&2
  done
  stage "fuzzed ${#targets[@]} targets for ${fuzz_seconds} s each, $jobs at a time: no failure"
fi

if [[ "${VAM_SKIP_NOPLANNER:-0}" != 1 ]]; then
  # The libraries, the vam program and the tests without OMPL (docs/building.md, "Without
  # the planner"): what needs the planner is left out by CMake, so nothing may fail for
  # its absence. vam_header_check compiles each public header alone, without unity
  # batches or precompiled headers.
  noplanner_off=(-DVAM_BUILD_PLANNER=OFF -DVAM_BUILD_TESTS=ON -DVAM_BUILD_BENCHMARKS=OFF -DVAM_BUILD_PYTHON=OFF
    -DVAM_BUILD_SERVER=OFF)
  in_main=0
  if [[ "$(cd "$noplanner_dir" 2>/dev/null && pwd)" == "$(cd "$main_build" && pwd)" ]]; then in_main=1; fi
  if (( in_main )); then
    # NOPLANNER_BUILD_DIR=BUILD_DIR: the main tree, its tests done, is reconfigured
    # without the planner. The libraries keep their flags, so make rebuilds only what the
    # planner changes (the request layer, the program, the test registrations) and
    # relinks; a tree of its own compiled everything again (about 420 s of CPU time).
    # The options changed are recorded first, to be configured back after the tests.
    restore=()
    for option in VAM_BUILD_PLANNER VAM_BUILD_TESTS VAM_BUILD_BENCHMARKS VAM_BUILD_PYTHON VAM_BUILD_SERVER; do
      value="$(sed -n "s/^${option}:[A-Z]*=//p" "$main_build/CMakeCache.txt")"
      [[ -n "$value" ]] && restore+=("-D${option}=${value}")
    done
    cmake -S . -B "$main_build" "${noplanner_off[@]}" >/dev/null
    cmake --build "$main_build" -j "$jobs" --target all vam_header_check
    stage "$main_build reconfigured without the planner, built with vam_header_check"
  else
    # A tree of its own at -O1 without debug information: the cheapest compile that
    # still runs the tests at a usable speed.
    cmake -S . -B "$noplanner_dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 "${noplanner_off[@]}" >/dev/null
    cmake --build "$noplanner_dir" -j "$jobs" --target all vam_header_check
    stage "planner-off tree and vam_header_check built in $noplanner_dir"
  fi
  ctest --test-dir "$noplanner_dir" --output-on-failure -j "$jobs"
  stage "planner-off test suite passed"
  if (( in_main )) && [[ "${VAM_LEAVE_NOPLANNER:-0}" != 1 ]]; then
    # Back as it was, and `vam` rebuilt with the planner (the request layer and the
    # program again; the rest is relinked at the next build of the tree).
    cmake -S . -B "$main_build" "${restore[@]}" >/dev/null
    cmake --build "$main_build" -j "$jobs" --target vam
    stage "$main_build configured back (${restore[*]}), vam rebuilt"
  fi
fi

echo "==> [extra-checks] total $((SECONDS - total_start)) s" >&2
