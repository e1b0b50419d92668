#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the tests, the benchmarks and the sample
# data need. Safe to run any number of times: it installs only what is missing and does
# nothing (and needs no network) when everything is there.
#
# The FPGA reports (scripts/fpga-report) install their own extra tools from PyPI on demand;
# nothing here needs PyPI.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache git python3
  libopencv-dev opencv-doc libeigen3-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-opencv python3-numpy
  verilator yosys tcl device-tree-compiler
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null; then
  sudo=(sudo)
else
  echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
