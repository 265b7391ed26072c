# Sourced by the build scripts: `stage TEXT` prints "==> [PREFIX][N s] TEXT" on stderr,
# N the seconds since the previous stage line (or since sourcing), so that every stage's
# time is in the log. STAGE_PREFIX (e.g. "[extra-checks] ") is put before the time.
stage_start=$SECONDS
stage() {
  local now=$SECONDS
  echo "==> ${STAGE_PREFIX:-}[$((now - stage_start)) s] $*" >&2
  stage_start=$now
}
