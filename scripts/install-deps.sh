#!/usr/bin/env bash
# Installs the Debian 12 packages fingerforge builds on, only those missing.
# Idempotent: when everything is present it changes nothing and runs no apt-get at all.
# Usage: scripts/install-deps.sh [build|test]   (test adds the test-only tools)
set -euo pipefail

mode=${1:-build}

build_pkgs=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev
  libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-modeling-data-dev
  libocct-foundation-dev libocct-ocaf-dev
  lib3mf-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev coinor-libclp-dev libqhull-dev libsqlite3-dev libnlopt-cxx-dev
  libcairo2-dev zlib1g-dev fonts-dejavu-core
  libmujoco-dev libcgal-dev
)
test_pkgs=(
  clang libclang-rt-14-dev
  chromium
  python3-dev python3-venv pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-pandas
  liburdfdom-tools
  openmpi-bin libopenmpi-dev
)
# The report's browser test drives chromium with playwright-core under Node.js (>= 18):
# Debian's nodejs and npm, unless a node and npm are already installed (e.g. NodeSource's).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  test_pkgs+=(nodejs npm)
fi

pkgs=("${build_pkgs[@]}")
if [ "$mode" = test ]; then pkgs+=("${test_pkgs[@]}"); fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
