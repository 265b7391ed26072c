# Sourced by the build scripts, after `set -euo pipefail`: the project's root as `here`
# (and the working folder), `jobs` (JOBS, default the number of cores), and `stage TEXT`,
# which prints "==> PREFIX[N s, C s CPU] TEXT" on stderr, N the seconds since the previous
# stage line (or since sourcing) and C the CPU time (user + system) of the commands this
# script ran in that time, so that every stage's time is in the log (on a shared machine
# the CPU time says what the stage costs; on an idle 2-core one a compile's wall time is
# about half of it). STAGE_PREFIX (e.g. "[extra-checks] ") is put before the time.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
jobs="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
# children_cpu: sets stage_cpu_now to the CPU seconds (user + system) of the finished
# children of this shell (`times`, run in this shell: in a subshell it would see only the
# subshell's).
stage_times="$(mktemp)"
trap 'rm -f "$stage_times"' EXIT
children_cpu() {
  times >"$stage_times"
  stage_cpu_now="$(tail -n 1 "$stage_times" | awk '{ s = 0
    for (i = 1; i <= NF; i++) { split($i, p, /[ms]/); s += p[1] * 60 + p[2] } printf "%.0f", s }')"
}
stage_start=$SECONDS
children_cpu
stage_cpu=$stage_cpu_now
stage() {
  local now=$SECONDS cpu
  children_cpu
  cpu=$stage_cpu_now
  echo "==> ${STAGE_PREFIX:-}[$((now - stage_start)) s, $((cpu - stage_cpu)) s CPU] $*" >&2
  stage_start=$now
  stage_cpu=$cpu
}
