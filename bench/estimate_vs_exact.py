#!/usr/bin/python3
"""The `epo` builder's EPO estimate against the exact EPO, from bench_epo_builder tables.

    bench/estimate_vs_exact.py TABLE.md...

Reads every row with an estimate (builder `epo` or `epo:` with alpha > 0), groups them by mode
(object splits, spatial splits, pre-splits, both; the option table's keys, docs/cli.md) and prints per mode the number of trees, Pearson's r of
(estimate, exact) and the range of estimate / exact, as docs/builder.md shows them.
"""
import math
import sys


def rows(path):
    with open(path) as f:
        for line in f:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            is_epo = cells[1] == "epo" or cells[1].startswith("epo:") if len(cells) > 1 else False
            if len(cells) < 5 or not is_epo or cells[4] in ("-", "0.000"):
                continue
            yield cells[0], cells[1], float(cells[3]), float(cells[4])


def mode(config):
    keys = dict(kv.split("=") for kv in config[len("epo:"):].split(",") if "=" in kv)
    spatial = keys.get("spatial_splits") == "true"
    presplit = float(keys.get("presplit_budget", 0)) > 0
    return {(False, False): "object splits", (True, False): "spatial splits",
            (False, True): "pre-splits", (True, True): "spatial + pre-splits"}[(spatial, presplit)]


def pearson(xs, ys):
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy)


def main(paths):
    groups = {}
    for p in paths:
        for scene, config, exact, est in rows(p):
            groups.setdefault(mode(config), []).append((exact, est))
    print("| mode | trees | Pearson r (est, exact) | est / exact |")
    print("|---|---:|---:|---|")
    for m, v in groups.items():
        exact, est = [e for e, _ in v], [s for _, s in v]
        ratios = [s / e for e, s in v]
        r = pearson(est, exact) if len(v) > 2 else float("nan")
        print(f"| {m} | {len(v)} | {r:.4f} | {min(ratios):.2f} - {max(ratios):.2f} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
