"""Trees built in Python against the CLI's JSON, .bvh files both ways, and option errors."""

import ast
import os

import numpy as np
import pytest

import epobvh
from conftest import SCENE, SOURCE_DIR, cli_error, cli_json, run_cli

BUILDS = [
    ("sah", {}, []),
    ("sbvh", {"max_leaf": 2}, ["--max-leaf", 2]),
    ("epo", {"spatial_splits": True, "alpha": 0.3}, ["--spatial-splits", "--alpha", 0.3]),
]


@pytest.mark.parametrize("builder, kwargs, flags", BUILDS)
def test_build_and_metrics_match_cli_json(tmp_path, scene, builder, kwargs, flags):
    tree = epobvh.build(scene, builder, **kwargs)
    j = cli_json(tmp_path, "metrics", SCENE, "--builder", builder, *flags)
    assert tree.description == j["tree"]["description"]
    m = j["metrics"]
    assert epobvh.sah(tree) == m["sah"]
    stats = epobvh.tree_stats(tree)
    for key in ("nodes", "inner", "leaves", "refs", "max_depth", "leaf_sizes"):
        assert stats[key] == m[key], key
    e = epobvh.epo(scene, tree)
    assert (e.epo, e.inner, e.leaves) == pytest.approx(
        (m["epo"]["epo"], m["epo"]["inner"], m["epo"]["leaves"]), rel=1e-12)
    depths = [[d["inner"], d["leaves"]] for d in m["epo"]["by_depth"]]
    np.testing.assert_allclose(e.by_depth, depths, rtol=1e-12)


def test_costs_are_keywords(tmp_path, scene):
    tree = epobvh.build(scene, "sah", ct=2.0, ci=0.5)
    j = cli_json(tmp_path, "metrics", SCENE, "--builder", "sah", "--ct", 2, "--ci", 0.5)
    assert tree.description == j["tree"]["description"]
    assert epobvh.sah(tree, ct=2.0, ci=0.5) == j["metrics"]["sah"]


def test_bvh_files_both_ways(tmp_path, scene):
    ours = epobvh.build(scene, "epo")
    ours.save(str(tmp_path / "py.bvh"))
    j = cli_json(tmp_path, "metrics", SCENE, "--bvh", tmp_path / "py.bvh")
    assert j["tree"]["description"] == ours.description
    assert j["metrics"]["sah"] == epobvh.sah(ours)
    run_cli("build", SCENE, "--builder", "epo", "-o", tmp_path / "cli.bvh")
    theirs = epobvh.load_bvh(str(tmp_path / "cli.bvh"), scene)
    assert theirs == ours and theirs.topology_hash == ours.topology_hash
    assert theirs.description == ours.description and theirs.builder == "epo"
    other = epobvh.load_scene("builtin:room?tris=2000&seed=4")
    with pytest.raises(ValueError, match="the tree was built for another scene"):
        epobvh.load_bvh(str(tmp_path / "cli.bvh"), other)


def test_nodes_and_refs_are_structured_views(scene):
    tree = epobvh.build(scene, "sbvh")
    nodes, refs = tree.nodes, tree.refs
    assert nodes.dtype.names == ("lo", "hi", "index", "count") and nodes.dtype.itemsize == 32
    assert len(nodes) == len(tree) and not nodes.flags.writeable
    leaves = nodes[nodes["count"] > 0]
    assert leaves["count"].sum() == len(refs) >= len(scene)
    assert set(np.unique(refs)) == set(range(len(scene)))
    lo, hi = scene.bounds
    assert np.array_equal(nodes[0]["lo"], np.float32(lo)) and np.array_equal(nodes[0]["hi"], np.float32(hi))
    inner = nodes[nodes["count"] == 0]
    for child in (inner["index"], inner["index"] + 1):
        assert (nodes[child]["lo"] >= inner["lo"]).all() and (nodes[child]["hi"] <= inner["hi"]).all()
    assert tree.validate(scene) == []


def test_epo_per_node_arrays(scene):
    tree = epobvh.build(scene, "sah")
    e = epobvh.epo(scene, tree)
    assert len(e.node_area) == len(e.contribution) == len(tree)
    assert e.contribution.sum() == pytest.approx(e.epo, rel=1e-9)
    is_leaf = tree.nodes["count"] > 0
    assert np.allclose(e.node_cost[~is_leaf], 1.2)
    assert np.allclose(e.node_cost[is_leaf], tree.nodes["count"][is_leaf])


@pytest.mark.parametrize(
    "builder, kwargs, flags",
    [
        ("epo", {"alpha": 2.0}, ["--alpha", 2]),
        ("sah", {"max_leaf": 0}, ["--max-leaf", 0]),
        ("sah", {"ct": float("inf")}, ["--ct", "inf"]),
        ("sah", {"spatial_splits": True}, ["--spatial-splits"]),
        ("epo", {"max_refs": 2.0}, ["--max-refs", 2]),
    ],
)
def test_option_errors_are_the_clis(scene, builder, kwargs, flags):
    with pytest.raises(ValueError) as e:
        epobvh.build(scene, builder, **kwargs)
    assert str(e.value) == cli_error("build", SCENE, "--builder", builder, *flags, "-o", os.devnull)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"max_leafs": 4}, "unknown option 'max_leafs'; valid options: max_leaf, min_leaf"),
        ({"max_leaf": 2.5}, "option --max-leaf = 2.5: must be an integer"),
        ({"spatial_splits": 1}, "option --spatial-splits = 1: must be true or false"),
        ({"epo_weight": "deep"}, "option --epo-weight = deep: must be one of"),
    ],
)
def test_bad_keywords_name_the_option(scene, kwargs, message):
    with pytest.raises(ValueError, match=message):
        epobvh.build(scene, "epo", **kwargs)


def test_unknown_builder(scene):
    for kwargs in ({}, {"alpha": 0.5}):
        with pytest.raises(ValueError, match="unknown builder 'sahh'; valid builders: sah"):
            epobvh.build(scene, "sahh", **kwargs)


def test_stub_lists_every_option():
    stub = ast.parse(open(os.path.join(SOURCE_DIR, "python", "epobvh", "__init__.pyi")).read())
    build = next(f for f in stub.body if isinstance(f, ast.FunctionDef) and f.name == "build")
    assert [a.arg for a in build.args.kwonlyargs] == [row["key"] for row in epobvh.build_options()]
    names = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    submodules = [n for n in stub.body if isinstance(n, ast.ImportFrom) and n.level == 1]
    names |= {a.asname for n in submodules for a in n.names}
    assert names == {n for n in dir(epobvh) if not n.startswith("_")}


def test_numpy_and_large_integers_are_integers(scene):
    a = epobvh.build(scene, "sah", max_leaf=np.int64(2), seed=2**64 - 1)
    assert a == epobvh.build(scene, "sah", max_leaf=2)
    assert "max_leaf=2" in a.description
