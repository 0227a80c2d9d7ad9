#!/usr/bin/python3
"""Builds a few trees of one scene and plots their SAH, EPO and measured diffuse-ray cost.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/compare_builders.py \\
        --scene "builtin:tilted?tris=50000" --out builders.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import epobvh  # noqa: E402

BUILDS = {
    "sah": {},
    "sbvh": {},
    "embree-high": {},
    "epo": {},
    "epo spatial": {"spatial_splits": True},
}


def measure(scene, rays):
    """SAH, EPO and the mean measured cost per ray of each build."""
    rows = []
    for label, options in BUILDS.items():
        tree = epobvh.build(scene, label.split()[0], **options)
        (traced,) = epobvh.trace(scene, tree, rays)
        rows.append((label, epobvh.sah(tree), epobvh.epo(scene, tree).epo, traced.cost.mean()))
        print(f"{label:12s} SAH {rows[-1][1]:8.2f}  EPO {rows[-1][2]:8.2f}  cost {rows[-1][3]:8.2f}")
    return rows


def plot(rows, title, path):
    labels = [r[0] for r in rows]
    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, name in enumerate(("SAH", "EPO", "measured cost")):
        ax.bar(x + (k - 1) * 0.27, [r[k + 1] for r in rows], 0.27, label=name)
    ax.set_xticks(x, labels)
    ax.set_ylabel("cost (c_t = 1.2, c_i = 1)")
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default="builtin:tilted?tris=50000")
    p.add_argument("--rays", default="diffuse:100000")
    p.add_argument("--out", default="builders.png")
    a = p.parse_args()
    scene = epobvh.load_scene(a.scene)
    plot(measure(scene, a.rays), f"{a.scene}, {a.rays}", a.out)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
