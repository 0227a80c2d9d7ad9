#!/usr/bin/env python3
"""Runs every command block the docs mark runnable, so that the documented commands cannot drift
from the program: a fenced block opened with the line "```sh test" in README.md or docs/*.md.

Each block runs with bash -euo pipefail in a fresh empty folder, with the built epobvh first on
PATH and EPOBVH_SOURCE_DIR the repository (for files like experiments/demo.toml). A block must
finish within its time limit; the blocks are written to run in seconds on built-in scenes.

    run_doc_blocks.py SOURCE_DIR BIN_DIR
"""
import os
import pathlib
import subprocess
import sys
import tempfile

FENCE = "```sh test"
TIMEOUT_S = 300


def blocks(path):
    """(first line number, text) of each runnable block of a Markdown file."""
    lines = path.read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        if lines[i].strip() == FENCE:
            start, body = i + 2, []
            i += 1
            while i < len(lines) and lines[i].strip() != "```":
                body.append(lines[i])
                i += 1
            if i == len(lines):
                raise SystemExit(f"{path}:{start - 1}: runnable block is not closed")
            out.append((start, "\n".join(body) + "\n"))
        i += 1
    return out


def main():
    source, bin_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    files = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ.get('PATH', '')}",
               EPOBVH_SOURCE_DIR=str(source))
    ran, failed = 0, []
    for f in files:
        for line, text in blocks(f):
            where = f"{f.relative_to(source)}:{line}"
            with tempfile.TemporaryDirectory(prefix="epobvh_doc_") as tmp:
                try:
                    r = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=tmp, env=env,
                                       capture_output=True, text=True, timeout=TIMEOUT_S)
                    status, log = r.returncode, r.stdout + r.stderr
                except subprocess.TimeoutExpired:
                    status, log = "timeout", ""
            ran += 1
            print(f"{where}: {'ok' if status == 0 else 'FAILED (' + str(status) + ')'}")
            if status != 0:
                failed.append(where)
                print(log[-4000:])
    print(f"{ran} runnable blocks, {len(failed)} failed")
    if ran == 0:
        print("no runnable blocks found: the docs lost their marks")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
