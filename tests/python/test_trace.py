"""Per-ray counts in Python against the CLI's trace of the same rays: by spec and from its file."""

import numpy as np
import pytest

import epobvh
from conftest import SCENE, cli_json

SPEC = "diffuse:3000,ao:1000,primary:40x30"


def assert_matches_cli_set(result, j):
    """A TraceResult against one of the CLI's ray-set objects."""
    assert result.kind == j["kind"] and len(result) == j["rays"]
    assert int(result.hit.sum()) == j["hits"]
    for key in ("inner", "leaves", "tris"):
        assert getattr(result, key).mean() == pytest.approx(j[key + "_per_ray"], rel=1e-12), key
    assert result.cost.astype(np.float64).mean() == pytest.approx(j["m_mean"], rel=1e-6)
    assert result.leaves.std() == pytest.approx(j["lcv"], rel=1e-9)


def test_spec_matches_cli(tmp_path, scene):
    tree = epobvh.build(scene, "sah")
    j = cli_json(tmp_path, "trace", SCENE, "--builder", "sah", "--rays", SPEC, "--no-embree-check")
    results = epobvh.trace(scene, tree, SPEC)
    assert len(results) == 3
    for r, s in zip(results, j["trees"][0]["rays"]):
        assert_matches_cli_set(r, s)


def test_numpy_rays_from_the_cli_file(tmp_path, scene):
    tree = epobvh.build(scene, "epo")
    j = cli_json(tmp_path, "trace", SCENE, "--builder", "epo", "--rays", SPEC, "--save-rays",
                 tmp_path / "rays.bin", "--seed", 5, "--no-embree-check")
    saved = epobvh.load_rays(str(tmp_path / "rays.bin"))
    generated = epobvh.generate_rays(scene, SPEC, seed=5)
    for (kind, rows), (gkind, grows), s in zip(saved, generated, j["trees"][0]["rays"]):
        assert kind == gkind and np.array_equal(rows, grows)
        assert rows.shape == (s["rays"], 8) and rows.dtype == np.float32
        # User rays are closest-hit (traced as primary and diffuse are) unless any_hit.
        r = epobvh.trace(scene, tree, rows, any_hit=kind == "ao")
        assert r.kind == ("ao" if kind == "ao" else "diffuse")
        assert_matches_cli_set(r, dict(s, kind=r.kind))


def test_org_dir_equals_rows(scene):
    tree = epobvh.build(scene, "sah")
    (_, rows), = epobvh.generate_rays(scene, "diffuse:500")
    a = epobvh.trace(scene, tree, rows)
    b = epobvh.trace(scene, tree, org=rows[:, 0:3], dir=rows[:, 4:7].astype(np.float64),
                     tmin=0.0, tmax=float("inf"))
    assert np.array_equal(rows[:, 3], np.zeros(500)) and np.isinf(rows[:, 7]).all()
    for key in ("inner", "leaves", "tris", "t", "triangle"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
    hit = a.hit
    assert np.isfinite(a.t[hit]).all() and (a.triangle[~hit] == 2**32 - 1).all()


@pytest.mark.parametrize(
    "rays, message",
    [
        (np.zeros((4, 6), np.float32), r"rays: expected an array of shape \(n, 8\)"),
        (np.array([[0, 0, 0, 0, np.nan, 1, 0, 1]]), "rays: ray 0"),
        (np.array([[0, 0, 0, 0, 0, 0, 0, 1]]), "rays: ray 0"),
        ("diffuse:x", "diffuse:x"),
    ],
)
def test_bad_rays_raise_value_error(scene, rays, message):
    tree = epobvh.build(scene, "sah")
    with pytest.raises(ValueError, match=message):
        epobvh.trace(scene, tree, rays)


def test_a_tree_measures_only_its_own_scene(scene):
    tree = epobvh.build(scene, "sah")
    moved = epobvh.Scene(scene.triangles + np.float32(1))
    with pytest.raises(ValueError, match="the tree was built for another scene than <array>"):
        epobvh.trace(moved, tree, "diffuse:10")
    with pytest.raises(ValueError, match="the tree was built for another scene"):
        epobvh.epo(moved, tree)
