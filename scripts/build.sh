#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds the release preset into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
