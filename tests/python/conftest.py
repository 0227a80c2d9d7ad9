"""What the Python tests share: the CLI they compare with, run on the same small scenes."""

import json
import os
import subprocess

import pytest

import epobvh

CLI = os.environ.get("EPOBVH_CLI", "epobvh")
SOURCE_DIR = os.environ.get("EPOBVH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCENE = "builtin:room?tris=2000&seed=3"


def run_cli(*args, status=0):
    """Runs the CLI; returns its stderr, after checking its exit status."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == status, r.stderr
    return r.stderr


def cli_json(tmp_path, *args):
    """The JSON report of a CLI command."""
    out = tmp_path / "cli.json"
    run_cli(*args, "--json", out)
    return json.loads(out.read_text())


def cli_error(*args):
    """The message of a CLI command that fails with status 2, without its "epobvh: error: "."""
    err = run_cli(*args, status=2)
    line = next(l for l in err.splitlines() if l.startswith("epobvh: error: "))
    return line[len("epobvh: error: "):]


@pytest.fixture(scope="session")
def scene():
    return epobvh.load_scene(SCENE)
