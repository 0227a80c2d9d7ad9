#!/usr/bin/env bash
# Installs every Debian 12 package epobvh needs to build, test, run the demo and plot.
# Idempotent: when everything is present it only checks (about a second) and installs nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang libfuzzer-14-dev
  libembree-dev libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libceres-dev
  libtbb-dev libomp-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libspdlog-dev libtomlplusplus-dev
  libassimp-dev libstb-dev zlib1g-dev
  python3 python3-dev python3-matplotlib python3-pandas python3-numpy pybind11-dev python3-pytest
  snakemake
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
