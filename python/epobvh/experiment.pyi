# Type stubs of the submodule epobvh.experiment (python/src/experiments.cpp).
from typing import Any

def run(
    config: str,
    out: str | None = None,
    *,
    threads: int = 0,
    force: bool = False,
    save_rays: bool = True,
    progress: bool = False,
) -> dict[str, Any]:
    """Runs (or resumes) a config's cells into OUT (default out/<config stem>); a summary dict."""

def report(results_dir: str) -> str:
    """Fits alpha per scene and ray type and writes the report; the path of report.md."""
