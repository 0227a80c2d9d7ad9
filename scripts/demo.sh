#!/usr/bin/env bash
# The main job of the README: set up, build, run the demo experiment on the built-in scenes
# (experiments/demo.toml: every builder at several parameters, SAH, exact EPO, measured traversal
# cost of three ray types, alpha fitted per scene) and write its report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=out/demo
build/release/bin/epobvh experiment run experiments/demo.toml --out "$out"
build/release/bin/epobvh experiment report "$out"
echo "demo: the report is in $out/report/report.md (tables, LaTeX tables and plots beside it)"
