#!/usr/bin/python3
"""The tables behind docs/paper/findings.md, from an experiment folder with its report.

    /usr/bin/python3 experiments/report/findings.py RESULTS_DIR > TABLES.md

RESULTS_DIR holds results.csv, fit.csv and populations.csv (`epobvh experiment report` writes the
last two) and report/tables/epo_gain.csv. Per scene and ray type it prints: alpha
fitted to counts and to time with standard errors, bootstrap intervals and the spread over ray
seeds; p against SAH alone on all trees and on the similar-SAH trees; the correlation of m with
SAH, p and p plus the best extra term within the object-split and spatial-split clusters; the
timing noise; the fitted alpha beside the constants tinybvh uses; and whether the epo builder's
measured gain is the one p predicts.
"""

import math
import os
import sys

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report import first_seed, fmt, interval, markdown_table, pm  # noqa: E402

# The alphas tinybvh's EPO code quotes for Aila et al.'s scenes (shared/REFERENCES.md).
TINYBVH = {"default": 0.71, "conference": 0.41, "dragon": 0.61, "sanmiguel_partial": 0.72}
# The extra terms whose values are parts of m itself (leaves and triangle tests by ray kind).
COUNT_TERMS = {"leaves_per_hit_ray", "leaves_per_miss_ray", "tris_per_hit_ray",
               "tris_per_miss_ray"}
CLUSTERS = {"object-splits": lambda d: d["refs"] <= d["triangles"],
            "spatial-splits": lambda d: d["refs"] > d["triangles"]}


def alpha_table(fits):
    """alpha to counts and to time: first seed's value ± s.e. and bootstrap interval, and the
    mean and spread (max - min) over the seeds."""
    header = ["scene", "rays", "seeds", "α counts", "95% boot.", "seed spread", "R²",
              "α time", "95% boot.", "seed spread", "R² time"]
    rows = []
    for (scene, rays), g in fits.groupby(["scene", "rays"], sort=False):
        f = g.iloc[0]
        spread = lambda c: fmt(g[c].max() - g[c].min()) if len(g) > 1 else "–"
        rows.append([scene, rays, str(len(g)), pm(f["alpha"], f["alpha_se"]),
                     interval(f["alpha_boot_lo"], f["alpha_boot_hi"]), spread("alpha"),
                     fmt(f["r2"]), pm(f["time_alpha"], f["time_alpha_se"]),
                     interval(f["time_alpha_boot_lo"], f["time_alpha_boot_hi"]),
                     spread("time_alpha"), fmt(f["time_r2"])])
    return header, rows


def population_table(populations):
    """p against SAH alone on all trees and on the similar-SAH trees: R² (centred, as fit.md) and
    the leave-one-out mean relative error of m ≈ k p and of m ≈ k SAH."""
    header = ["scene", "rays", "population", "trees", "α", "R² p", "R² SAH", "LOO p",
              "LOO SAH", "p beats SAH"]
    rows = []
    first = first_seed(populations)
    for _, p in first[first["population"].isin(["all", "similar-sah"])].iterrows():
        beats = str(p["p_beats_sah"]).lower() == "true"
        rows.append([p["scene"], p["rays"], p["population"], str(int(p["trees"])),
                     pm(p["alpha"], p["alpha_se"]), fmt(p["r2"]), fmt(p["r2_sah"]),
                     pct(p["loo_p"]), pct(p["loo_sah"]), "yes" if beats else "no"])
    return header, rows


def pct(v):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{100 * v:.2f}%"


def best_fit(m, sah, epo, x=None):
    """m ≈ k p (+ b x) by least squares over an alpha grid: (alpha, fitted values)."""
    best = (math.inf, 0.0, None)
    for alpha in np.linspace(0, 1, 201):
        p = (1 - alpha) * sah + alpha * epo
        a = p[:, None] if x is None else np.c_[p, x]
        coef, *_ = np.linalg.lstsq(a, m, rcond=None)
        fitted = a @ coef
        ssr = float(((m - fitted) ** 2).sum())
        if ssr < best[0]:
            best = (ssr, alpha, fitted)
    return best[1], best[2]


def r(a, b):
    return float(np.corrcoef(a, b)[0, 1]) if len(a) > 2 and np.std(a) > 0 else math.nan


def cluster_table(results):
    """Within each cluster: r of m with SAH, with p, with p plus the sampled EPO (the one extra
    term computed without a traversal), with p plus m_oracle (a traversal of rays that know their
    hit distance) and with p plus the best count term (a part of m itself)."""
    header = ["scene", "rays", "cluster", "trees", "r(m, SAH)", "r(m, p)", "p + epo_sampled",
              "p + m_oracle", "best count term", "r"]
    rows = []
    for (scene, rays), g in first_seed(results).groupby(["scene", "rays"], sort=False):
        for cluster, select in CLUSTERS.items():
            d = g[select(g)]
            if len(d) < 5:
                continue
            m, sah, epo = (d[c].to_numpy(float) for c in ("m_mean", "sah", "epo"))

            def with_term(t):
                x = d[t].to_numpy(float)
                if not np.isfinite(x).all() or np.std(x) == 0:
                    return math.nan
                return r(m, best_fit(m, sah, epo, x)[1])

            counts = {t: with_term(t) for t in sorted(COUNT_TERMS)}
            best = max(counts, key=lambda t: -math.inf if math.isnan(counts[t]) else counts[t])
            rows.append([scene, rays, cluster, str(len(d)), fmt(r(m, sah)),
                         fmt(r(m, best_fit(m, sah, epo)[1])), fmt(with_term("epo_sampled")),
                         fmt(with_term("m_oracle")), best, fmt(counts[best])])
    return header, rows


def time_cost_table(results):
    """The timing kernel's own cost constants: time per ray ≈ t0 + t_n (inner nodes visited) +
    t_i (triangle tests), least squares over the trees (first seed). The fits use c_i / c_t =
    1 / 1.2; where the kernel's t_i / t_n differs, p weighs nodes and tests unlike the clock."""
    header = ["scene", "rays", "t0 (ns)", "t_n (ns / node)", "t_i (ns / test)", "t_i / t_n",
              "R²"]
    rows = []
    for (scene, rays), g in first_seed(results).groupby(["scene", "rays"], sort=False):
        t = g["time_per_ray_1t_s"].to_numpy(float) * 1e9
        if not np.isfinite(t).all():
            continue
        a = np.c_[np.ones(len(g)), g["nodes_per_ray"], g["tris_per_ray"]]
        coef, *_ = np.linalg.lstsq(a, t, rcond=None)
        r2 = 1 - ((t - a @ coef) ** 2).sum() / ((t - t.mean()) ** 2).sum()
        rows.append([scene, rays, fmt(coef[0], 1), fmt(coef[1], 2), fmt(coef[2], 2),
                     fmt(coef[2] / coef[1], 2), fmt(r2)])
    return header, rows


def timing_noise_table(results):
    """The same tree timed on rays of different seeds: the spread of its time per ray (median
    over trees of max/min - 1) against the spread between trees (max/min - 1 over the trees of
    the first seed), beside the same figures for the counted m."""
    header = ["scene", "rays", "seeds", "time: same tree", "time: between trees",
              "m: same tree", "m: between trees"]
    rows = []
    for (scene, rays), g in results.groupby(["scene", "rays"], sort=False):
        seeds = g["ray_seed"].nunique()
        if seeds < 2:
            continue
        first = g[g["ray_seed"] == g["ray_seed"].iloc[0]]

        def spread(col):
            within = g.groupby("tree")[col].agg(lambda v: v.max() / v.min() - 1).median()
            return pct(within), pct(first[col].max() / first[col].min() - 1)

        rows.append([scene, rays, str(seeds), *spread("time_per_ray_1t_s"), *spread("m_mean")])
    return header, rows


def tinybvh_table(fits):
    header = ["scene", "α diffuse", "α primary", "α ao", "α time (diffuse)", "tinybvh"]
    rows = []
    first = first_seed(fits)
    for scene, g in first.groupby("scene", sort=False):
        by = {row["rays"]: row for _, row in g.iterrows()}
        cell = lambda t, c="alpha": pm(by[t][c], by[t][c + "_se"]) if t in by else ""
        quoted = TINYBVH.get(scene)
        rows.append([scene, cell("diffuse"), cell("primary"), cell("ao"),
                     cell("diffuse", "time_alpha"),
                     f"{quoted}" if quoted is not None else f"{TINYBVH['default']} (default)"])
    return header, rows


def gain_table(gains):
    """How well p / p0 and SAH / SAH0 predict the epo trees' measured m / m0."""
    header = ["scene", "rays", "epo trees", "m / m₀ range", "mean |p/p₀ − m/m₀|",
              "mean |SAH/SAH₀ − m/m₀|", "r(m/m₀, p/p₀)"]
    rows = []
    for (scene, rays), g in gains.groupby(["scene", "rays"], sort=False):
        m, p, s = (g[c].to_numpy(float) for c in ("measured", "predicted", "sah_ratio"))
        rows.append([scene, rays, str(len(g)), f"{m.min():.3f}–{m.max():.3f}",
                     fmt(np.abs(p - m).mean(), 4), fmt(np.abs(s - m).mean(), 4), fmt(r(m, p))])
    return header, rows


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    read = lambda name: pd.read_csv(os.path.join(d, name))
    results, fits = read("results.csv"), read("fit.csv")
    populations = read("populations.csv")
    gains = read(os.path.join("report", "tables", "epo_gain.csv"))
    sections = [
        ("α fitted to counts and to time", alpha_table(fits)),
        ("p against SAH alone (leave-one-out mean relative error, first seed)",
         population_table(populations)),
        ("Within the clusters: r of m with SAH, p and p plus one extra term (first seed)",
         cluster_table(results)),
        ("Timing noise: the same tree on rays of another seed", timing_noise_table(results)),
        ("The timing kernel's cost per node and per triangle test", time_cost_table(results)),
        ("Fitted α beside tinybvh's constants (first seed)", tinybvh_table(fits)),
        ("The epo builder's measured gain against p's prediction", gain_table(gains)),
    ]
    print(f"<!-- generated by experiments/report/findings.py {d} -->\n")
    for title, (header, rows) in sections:
        print(f"## {title}\n")
        print(markdown_table(header, rows, ["l"] * 3 + ["r"] * (len(header) - 3)))


if __name__ == "__main__":
    main()
