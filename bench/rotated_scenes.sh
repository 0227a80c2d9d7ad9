#!/usr/bin/env bash
# The shared architectural scenes rotated off the axes, three rotations each, into DIR:
# SCENE_r1 (23, 37, 11 degrees about x, y, z), SCENE_r2 (-51, 14, 68), SCENE_r3 (8, -29, -42).
#   bench/rotated_scenes.sh DIR [SCENES_DIR]
set -euo pipefail
out=${1:?usage: bench/rotated_scenes.sh DIR [SCENES_DIR]}
src=${2:-../shared/scenes}
here=$(dirname "$0")
mkdir -p "$out"
for s in sibenik conference sponza_dabrovic; do
  /usr/bin/python3 "$here/rotate_scene.py" "$src/$s.ply.gz" "$out/${s}_r1.ply.gz" 23 37 11
  /usr/bin/python3 "$here/rotate_scene.py" "$src/$s.ply.gz" "$out/${s}_r2.ply.gz" -51 14 68
  /usr/bin/python3 "$here/rotate_scene.py" "$src/$s.ply.gz" "$out/${s}_r3.ply.gz" 8 -29 -42
done
