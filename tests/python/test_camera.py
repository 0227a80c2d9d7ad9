"""The primary camera in Python: the scene file's sidecar SCENE.camera by default, as the CLI's,
an explicit camera= over it, and "outside" for the view from outside."""

import re

import numpy as np
import pytest

import epobvh
from conftest import SCENE, run_cli

INSIDE = "eye=2,1.7,2 target=18,1.2,18 fov=70"


def primary(scene, **kw):
    ((kind, rows),) = epobvh.generate_rays(scene, "primary:32x24", **kw)
    assert kind == "primary"
    return rows


@pytest.fixture
def files(tmp_path):
    """room.ply with room.camera beside it, and the same triangles in bare.ply without one."""
    run_cli("scene", SCENE, "-o", tmp_path / "room.ply")
    (tmp_path / "bare.ply").write_bytes((tmp_path / "room.ply").read_bytes())
    (tmp_path / "room.camera").write_text("# inside\n" + INSIDE + "\n")
    return epobvh.load_scene(str(tmp_path / "room.ply")), epobvh.load_scene(str(tmp_path / "bare.ply"))


def test_the_sidecar_is_the_default(files, tmp_path):
    with_sidecar, bare = files
    rays = primary(with_sidecar)
    assert np.array_equal(rays, primary(bare, camera=INSIDE))
    assert not np.array_equal(rays, primary(bare))
    # The CLI's rays for the same scene file are the same rays.
    run_cli("trace", tmp_path / "room.ply", "--builder", "sah", "--rays", "primary:32x24",
            "--save-rays", tmp_path / "rays.bin", "--no-embree-check")
    ((_, saved),) = epobvh.load_rays(str(tmp_path / "rays.bin"))
    assert np.array_equal(rays, saved)


def test_explicit_and_outside_override_the_sidecar(files):
    with_sidecar, bare = files
    other = "eye=10,1.5,3 target=10,1.5,18 fov=50"
    assert np.array_equal(primary(with_sidecar, camera=other), primary(bare, camera=other))
    assert np.array_equal(primary(with_sidecar, camera="outside"), primary(bare))
    tree = epobvh.build(with_sidecar, "sah")
    (traced,) = epobvh.trace(with_sidecar, tree, "primary:32x24", camera="outside")
    (plain,) = epobvh.trace(bare, epobvh.build(bare, "sah"), "primary:32x24")
    assert np.array_equal(traced.t, plain.t)


def test_a_malformed_sidecar_names_its_file_and_line(files, tmp_path):
    with_sidecar, _ = files
    (tmp_path / "room.camera").write_text("eye=1,2,3\nzoom=2\n")
    with pytest.raises(ValueError, match=re.escape(str(tmp_path / "room.camera") + ":2")):
        primary(with_sidecar)
