#!/usr/bin/env bash
# The test command of the README and of CI: set up, build, run every test through ctest.
# Tests that need ../shared/scenes skip cleanly when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --preset release -j"$(nproc)" "$@"
