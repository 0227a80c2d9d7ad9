#!/usr/bin/python3
"""Rotates a binary little-endian PLY scene (optionally gzipped) about x, then y, then z by the
given angles in degrees and writes it as a gzipped PLY: the shared scenes off the axes, for the
builders' tables in docs/results.md. Run with Debian's /usr/bin/python3 (numpy).

    bench/rotate_scene.py IN.ply.gz OUT.ply.gz AX AY AZ
"""
import gzip
import math
import sys

import numpy as np


def read_ply(path):
    data = gzip.open(path).read() if path.endswith(".gz") else open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    if "format binary_little_endian 1.0" not in header:
        sys.exit(f"{path}: only binary little-endian PLY is read")
    count = {l.split()[1]: int(l.split()[2]) for l in header if l.startswith("element ")}
    nv, nf = count["vertex"], count["face"]
    v = np.frombuffer(data, dtype="<f4", count=3 * nv, offset=end).reshape(-1, 3)
    faces = np.frombuffer(data, dtype=np.dtype([("n", "u1"), ("i", "<i4", 3)]), count=nf,
                          offset=end + 12 * nv)
    if np.any(faces["n"] != 3):
        sys.exit(f"{path}: only triangle faces (count byte 3) are read")
    return v, faces


def rotation(ax, ay, az):
    def about(angle, i, j):
        m = np.eye(3)
        c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        m[i, i] = m[j, j] = c
        m[i, j], m[j, i] = -s, s
        return m
    return about(az, 0, 1) @ about(ay, 2, 0) @ about(ax, 1, 2)


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    src, dst = sys.argv[1], sys.argv[2]
    v, faces = read_ply(src)
    v = (v.astype(np.float64) @ rotation(*map(float, sys.argv[3:6])).T).astype("<f4")
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
              f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
    with gzip.GzipFile(dst, "wb", compresslevel=6, mtime=0) as out:
        out.write(header.encode("ascii"))
        out.write(v.tobytes())
        out.write(faces.tobytes())


if __name__ == "__main__":
    main()
