"""An experiment run from Python gives the CLI's results, and its fits the CLI's; the report."""

import os

import pandas as pd
import pytest

import epobvh
from conftest import cli_json, run_cli

CONFIG = """
[[scene]]
name = "room"
spec = "builtin:room?tris=1500&seed=2"
[[rays]]
type = "diffuse"
count = 1000
[[builder]]
name = "sah"
max_leaf = [1, 2, 4, 8]
[[builder]]
name = "epo"
alpha = [0.25, 0.5, 0.75]
"""


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The same config run by Python and by the CLI."""
    tmp = tmp_path_factory.mktemp("experiment")
    config = tmp / "tiny.toml"
    config.write_text(CONFIG)
    summary = epobvh.experiment.run(str(config), str(tmp / "py"), threads=2)
    run_cli("experiment", "run", config, "--out", tmp / "cli")
    return config, summary, tmp


def test_run_matches_cli_and_resumes(runs):
    config, summary, tmp = runs
    assert summary["cells"] == 7 and summary["computed"] == 7 and summary["rows"] == 7
    again = epobvh.experiment.run(str(config), str(tmp / "py"))
    assert again["skipped"] == 7 and again["computed"] == 0
    ours = pd.read_csv(summary["results_csv"])
    theirs = pd.read_csv(tmp / "cli" / "results.csv")
    timeless = [c for c in ours.columns if not c.endswith("_s")]
    pd.testing.assert_frame_equal(ours[timeless], theirs[timeless])


def test_fit_csv_and_fit_of_its_columns_match_cli(runs, tmp_path):
    _, summary, _ = runs
    j = cli_json(tmp_path, "fit", summary["results_csv"], "--scene", "room", "--rays", "diffuse")
    expected = j[0]["fit"]["proportional"]
    f = epobvh.fit_csv(summary["results_csv"], "room", "diffuse")
    assert f.proportional.alpha == pytest.approx(expected["alpha"], rel=1e-9, abs=1e-12)
    assert f.proportional.k == pytest.approx(expected["k"], rel=1e-9)
    rows = pd.read_csv(summary["results_csv"])
    g = epobvh.fit(rows.sah, rows.epo, rows.m_mean)
    assert g.proportional.alpha == pytest.approx(f.proportional.alpha, rel=1e-6, abs=1e-9)


def test_report_is_written(runs):
    _, summary, tmp = runs
    report = epobvh.experiment.report(str(tmp / "py"))
    assert report.endswith("report.md") and os.path.getsize(report) > 0
