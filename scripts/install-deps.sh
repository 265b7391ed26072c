#!/usr/bin/env bash
# Installs, on Debian 12, whatever the build and the tests need and is missing.
# Usage: scripts/install-deps.sh [--tests]
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libompl-dev libboost-graph-dev
  libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  libboost-program-options-dev
  libcli11-dev nlohmann-json3-dev
  libnlopt-cxx-dev libhwy-dev libxxhash-dev
  ccache   # not a dependency: the build compiles through it when present (docs/building.md)
)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(catch2 libbenchmark-dev ompl-demos python3 sqlite3 chromium clang libclang-rt-14-dev libcpp-httplib-dev
             pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib)
fi

# The browser test drives Debian's Chromium with puppeteer-core from npm; node and npm
# come from Debian unless the machine has its own.
if [[ "${1:-}" == "--tests" ]] && ! command -v npm >/dev/null; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
