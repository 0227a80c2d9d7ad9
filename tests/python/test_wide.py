"""Wide trees (width=4 or 8) in Python: .bvh version 2 both ways, the structured view of the
wide nodes checked against the tree's own invariants, and the CLI's wide metrics."""

import numpy as np
import pytest

import epobvh
from conftest import SCENE, cli_json, run_cli

EMPTY = 0xFFFFFFFF


@pytest.mark.parametrize("width", [4, 8])
def test_save_load_compare_arrays(tmp_path, scene, width):
    tree = epobvh.build(scene, "sah", width=width)
    assert tree.width == width
    path = str(tmp_path / "wide.bvh")
    tree.save(path)
    back = epobvh.load_bvh(path, scene)
    assert back.width == width and back == tree
    assert back.topology_hash == tree.topology_hash
    assert back.description == tree.description and f"width={width}" in tree.description
    np.testing.assert_array_equal(back.wide_nodes, tree.wide_nodes)
    np.testing.assert_array_equal(back.wide_refs, tree.wide_refs)
    assert back.wide_bounds == tree.wide_bounds
    # The version field of docs/bvh-format.md.
    with open(path, "rb") as f:
        head = f.read(28)
    assert int.from_bytes(head[8:12], "little") == 2
    assert int.from_bytes(head[24:28], "little") == width


def test_wide_nodes_view_keeps_the_invariants(scene):
    tree = epobvh.build(scene, "sah", width=4, wide_max_leaf=3)
    nodes, refs = tree.wide_nodes, tree.wide_refs
    assert nodes.dtype.names == ("lo", "hi", "child", "count")
    assert nodes.dtype.itemsize == 256 and not nodes.flags.writeable
    used = ~((nodes["child"] == EMPTY) & (nodes["count"] == 0))
    assert not used[:, 4:].any()  # width 4: slots 4..7 unused
    leaf = used & (nodes["count"] > 0)
    inner = used & (nodes["count"] == 0)
    # Every node but the root is some slot's child exactly once, after its parent.
    children = nodes["child"][inner]
    assert sorted(children.tolist()) == list(range(1, len(nodes)))
    parent_of = np.repeat(np.arange(len(nodes)), inner.sum(axis=1))
    assert (children > parent_of).all()
    # The leaves cover the references once each, in order, and merged ones stay within the limit.
    first, count = nodes["child"][leaf], nodes["count"][leaf]
    order = np.argsort(first)
    assert first[order][0] == 0
    np.testing.assert_array_equal(first[order][1:], np.cumsum(count[order])[:-1])
    assert count.sum() == len(refs)
    assert sorted(refs.tolist()) == sorted(tree.refs.tolist())
    # Child boxes inside their parent's box (the root's is wide_bounds).
    lo, hi = np.asarray(tree.wide_bounds[0]), np.asarray(tree.wide_bounds[1])
    box_lo = np.zeros((len(nodes), 3), np.float32)
    box_hi = np.zeros((len(nodes), 3), np.float32)
    box_lo[0], box_hi[0] = lo, hi
    for n, s in zip(*np.nonzero(inner)):
        box_lo[nodes["child"][n, s]] = nodes["lo"][n, :, s]
        box_hi[nodes["child"][n, s]] = nodes["hi"][n, :, s]
    for n, s in zip(*np.nonzero(used)):
        assert (nodes["lo"][n, :, s] >= box_lo[n]).all() and (nodes["hi"][n, :, s] <= box_hi[n]).all()


def test_wide_metrics_match_cli_json(tmp_path, scene):
    tree = epobvh.build(scene, "sah", width=8)
    j = cli_json(tmp_path, "metrics", SCENE, "--builder", "sah", "--width", 8)
    m = j["metrics"]
    assert j["tree"]["description"] == tree.description
    assert m["width"] == 8
    assert epobvh.sah(tree) == m["sah"]
    stats = epobvh.tree_stats(tree)
    for key in ("nodes", "leaves", "refs", "max_depth", "leaf_sizes"):
        assert stats[key] == m[key], key
    e = epobvh.wide_epo(scene, tree)
    assert e["epo"] == pytest.approx(m["epo"]["epo"], rel=1e-12)
    with pytest.raises(ValueError, match="wide_epo"):
        epobvh.epo(scene, tree)


def test_cli_wide_file_loads_in_python(tmp_path, scene):
    run_cli("build", SCENE, "--builder", "sah", "--width", 4, "-o", tmp_path / "cli.bvh")
    theirs = epobvh.load_bvh(str(tmp_path / "cli.bvh"), scene)
    assert theirs == epobvh.build(scene, "sah", width=4)


def test_bad_width_names_the_option(scene):
    with pytest.raises(ValueError, match=r"option --width = 3: must be one of 2, 4, 8"):
        epobvh.build(scene, "sah", width=3)
    with pytest.raises(ValueError, match="--wide-max-leaf"):
        epobvh.build(scene, "sah", wide_max_leaf=2)


def test_trace_uses_the_wide_kernel(scene):
    binary = epobvh.build(scene, "sah")
    wide = epobvh.build(scene, "sah", width=4)
    b = epobvh.trace(scene, binary, "diffuse:2000")[0]
    w = epobvh.trace(scene, wide, "diffuse:2000")[0]
    np.testing.assert_array_equal(w.t, b.t)
    assert w.inner.sum() < b.inner.sum()
