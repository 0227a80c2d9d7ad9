"""`cmake --install` puts a module that imports from the prefix alone."""

import os
import subprocess
import sys


def test_installed_module_imports(tmp_path):
    build = os.environ["EPOBVH_BUILD_DIR"]
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path), "--component",
                    "python"], check=True, capture_output=True)
    found = [root for root, _, files in os.walk(tmp_path) if "__init__.pyi" in files]
    assert len(found) == 1 and found[0].endswith(os.path.join("site-packages", "epobvh"))
    env = dict(os.environ, PYTHONPATH=os.path.dirname(found[0]))
    r = subprocess.run([sys.executable, "-c", "import epobvh; print(epobvh.__file__, "
                        "len(epobvh.load_scene('builtin:room?tris=200')))"],
                       env=env, capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(str(tmp_path))
