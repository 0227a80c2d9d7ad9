"""Scenes from numpy arrays against the same triangles read from a file, and bad arrays."""

import numpy as np
import pytest

import epobvh
from conftest import SCENE, cli_error, cli_json


def write_obj(path, vertices, indices):
    """An OBJ written here, independently of the library's writer."""
    with open(path, "w") as f:
        for v in vertices:
            f.write("v {:.9g} {:.9g} {:.9g}\n".format(*v))
        for t in indices:
            f.write("f {} {} {}\n".format(*(t + 1)))


def random_mesh(n=50, m=80, seed=7):
    rng = np.random.default_rng(seed)
    indices = np.array([rng.choice(n, 3, replace=False) for _ in range(m)])
    return rng.uniform(-5, 5, (n, 3)).astype(np.float32), indices


def test_numpy_scene_equals_obj_file(tmp_path):
    vertices, indices = random_mesh()
    write_obj(tmp_path / "mesh.obj", vertices, indices)
    from_file = epobvh.load_scene(str(tmp_path / "mesh.obj"))
    from_arrays = epobvh.Scene(vertices, indices)
    from_soup = epobvh.Scene(vertices[indices])
    from_doubles = epobvh.Scene(vertices.astype(np.float64), indices.astype(np.uint32))
    for s in (from_arrays, from_soup, from_doubles):
        assert np.array_equal(s.triangles, from_file.triangles)
        assert s.fingerprint == from_file.fingerprint
        assert s.dropped == from_file.dropped


def test_zero_area_dropped_as_by_the_loader(tmp_path):
    vertices, indices = random_mesh()
    indices[3] = [1, 1, 2]
    write_obj(tmp_path / "mesh.obj", vertices, indices)
    for keep in (False, True):
        a = epobvh.Scene(vertices, indices, keep_degenerate=keep)
        f = epobvh.load_scene(str(tmp_path / "mesh.obj"), keep_degenerate=keep)
        assert len(a) == len(f) == len(indices) - (0 if keep else 1)
        assert np.array_equal(a.triangles, f.triangles)
        assert "triangle 3" in a.warnings[0]


def test_builtin_scene_matches_cli_scene_json(tmp_path, scene):
    j = cli_json(tmp_path, "scene", SCENE)["scene"]
    assert len(scene) == j["triangles"]
    assert scene.surface_area == j["surface_area"]
    assert scene.bounds == (tuple(j["bounds"]["lo"]), tuple(j["bounds"]["hi"]))


def test_triangles_view_is_read_only(scene):
    t = scene.triangles
    assert t.shape == (len(scene), 3, 3) and t.dtype == np.float32
    with pytest.raises(ValueError):
        t[0, 0, 0] = 1


@pytest.mark.parametrize(
    "args, message",
    [
        ((np.zeros((4, 2)), np.zeros((1, 3), int)), r"vertices: expected an array of shape \(n, 3\), got shape \(4, 2\)"),
        ((np.zeros((4, 3)), np.zeros((1, 4), int)), r"indices: expected an array of shape \(n, 3\), got shape \(1, 4\)"),
        ((np.zeros((4, 3)), np.zeros((1, 3))), "indices: expected an array of integers, got dtype float64"),
        ((np.zeros((3, 3, 2)),), r"triangles: expected an array of shape \(n, 3, 3\)"),
        ((np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]]), np.array([[0, 1, 2]])), r"vertices: row 2 is not finite: \(0, nan, 0\)"),
        ((np.array([[[0, 0, 0], [1, 0, 0], [0, np.inf, 0]]]),), "triangles: row 0 is not finite"),
        ((np.eye(3), np.array([[0, 1, 3]])), r"indices: row 0 refers to vertex 3, outside \[0, 3\)"),
        ((np.eye(3), np.array([[0, -1, 2]])), "refers to vertex -1"),
        ((np.zeros((0, 3)), np.zeros((0, 3), int)), "<array>: the scene has no triangles"),
        ((np.zeros((3, 3)), np.array([[0, 1, 2]])), "no usable triangles: all 1 are degenerate"),
    ],
)
def test_bad_arrays_raise_value_error(args, message):
    with pytest.raises(ValueError, match=message):
        epobvh.Scene(*args)


def test_out_of_range_message_is_the_loaders(tmp_path):
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 2e12, 0]], np.float32)
    write_obj(tmp_path / "far.obj", vertices, np.array([[0, 1, 2]]))
    with pytest.raises(ValueError) as from_array:
        epobvh.Scene(vertices, np.array([[0, 1, 2]]), name="far")
    from_cli = cli_error("scene", tmp_path / "far.obj")
    assert "is outside the coordinate range" in str(from_array.value)
    # The same words after the source ("FILE: line 3:" against "far: triangle 0:").
    assert str(from_array.value).split(": ", 2)[2] == from_cli.split(": ", 2)[2]


def test_save_reads_back(tmp_path, scene):
    scene.save(str(tmp_path / "room.ply"))
    assert np.array_equal(epobvh.load_scene(str(tmp_path / "room.ply")).triangles, scene.triangles)


def test_load_errors_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="unknown"):
        epobvh.load_scene("builtin:nothing")
    with pytest.raises(ValueError, match="missing.obj"):
        epobvh.load_scene(str(tmp_path / "missing.obj"))
