"""The example script runs and writes its plot."""

import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_compare_builders_writes_png(tmp_path):
    out = tmp_path / "builders.png"
    script = os.path.join(SOURCE_DIR, "examples", "python", "compare_builders.py")
    r = subprocess.run([sys.executable, script, "--scene", "builtin:room?tris=1000", "--rays",
                        "diffuse:2000", "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "epo spatial" in r.stdout
