#!/usr/bin/env bash
# The main job of the README: set up, build, and run the demo on the built-in scenes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=out/demo
mkdir -p "$out"
scenes=(builtin:room builtin:spheres builtin:slivers builtin:soup builtin:foliage builtin:tilted)
build/release/bin/epobvh compare "${scenes[@]}" --json "$out/compare.json" | tee "$out/compare.md"
echo "demo: the table is in $out/compare.md, the rows in $out/compare.json"
