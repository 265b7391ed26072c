# Sourced by the build scripts, after `set -euo pipefail`: the project's root as `here`
# (and the working folder), `jobs` (JOBS, default the number of cores), and `stage TEXT`,
# which prints "==> PREFIX[N s] TEXT" on stderr, N the seconds since the previous stage
# line (or since sourcing), so that every stage's time is in the log. STAGE_PREFIX
# (e.g. "[extra-checks] ") is put before the time.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
jobs="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
stage_start=$SECONDS
stage() {
  local now=$SECONDS
  echo "==> ${STAGE_PREFIX:-}[$((now - stage_start)) s] $*" >&2
  stage_start=$now
}
