"""Shared helpers of the Python package's tests: the `crumble` binary (the command line
whose outputs the package must reproduce) and the comparison of two directories with the
clock's readings removed, as tests/cli/layout_outputs_unchanged.rs removes them."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCENES = REPO / "scenes"

# What depends on the clock or the machine (the list of tests/cli/layout_outputs_unchanged.rs):
# JSON keys and CSV columns whose name contains one of these are left out of comparisons.
VOLATILE = ("seconds", "timing", "wall", "rss", "cpu", "elapsed", "threads", "jobs",
            "per_second", "memory")
# Not output: the lock records the pid and command of the process that held the directory.
NOT_OUTPUT = {".crumble.lock"}


def volatile(key: str) -> bool:
    k = key.lower()
    return any(w in k for w in VOLATILE)


def _strip(v):
    if isinstance(v, dict):
        return {k: _strip(x) for k, x in v.items() if not volatile(k)}
    if isinstance(v, list):
        return [_strip(x) for x in v]
    return v


def normalised(path: Path) -> bytes:
    """The file's bytes without the clock's readings: JSON keys and CSV columns of
    VOLATILE; Markdown lines that quote times or the machine's load. The rest to the byte."""
    data = path.read_bytes()
    name = path.name
    if name.endswith(".json"):
        return json.dumps(_strip(json.loads(data)), sort_keys=True).encode()
    if name.endswith(".csv"):
        lines = data.decode().split("\n")
        keep = [not volatile(c) for c in lines[0].split(",")]
        return "\n".join(",".join(c for c, k in zip(l.split(","), keep) if k) if l else l
                         for l in lines).encode()
    if name.endswith(".md"):
        return markdown_without_timings(data.decode()).encode()
    return data


def _timing_header(cell: str) -> bool:
    c = cell.lower()
    words = ("wall", "seconds", "cost", "µs", " ms", "cpu", "time (s)", " s")
    return any(c.rstrip().endswith(w.strip()) or w in c for w in words)


def markdown_without_timings(text: str) -> str:
    """Markdown without what is read off the clock: prose lines that quote wall or CPU
    time or the machine's load (the Stamp line among them), and the cells of table columns
    whose header names a time or a cost (the rule of layout_outputs_unchanged.rs)."""
    prose = ("wall", "seconds", "cpu", "µs", "load", " s ", " s.", " s,", " s)")
    out, drop, in_table = [], [], False
    for line in text.split("\n"):
        if line.startswith("|"):
            cells = line.strip("|").split("|")
            if not in_table:
                drop = [_timing_header(c) for c in cells]
                in_table = True
            out.append("|".join("" if i < len(drop) and drop[i] else c
                                for i, c in enumerate(cells)))
        else:
            in_table = False
            if not any(w in line.lower() for w in prose):
                out.append(line)
    return "\n".join(out)


def tree(d: Path) -> dict:
    return {str(p.relative_to(d)): normalised(p) for p in sorted(d.rglob("*"))
            if p.is_file() and p.name not in NOT_OUTPUT}


def assert_same_tree(a: Path, b: Path) -> None:
    ta, tb = tree(a), tree(b)
    assert sorted(ta) == sorted(tb), f"different files: {sorted(set(ta) ^ set(tb))}"
    differ = [f for f in ta if ta[f] != tb[f]]
    assert not differ, f"files differ (timing fields aside): {differ}"
    assert ta, "nothing compared"


@pytest.fixture(scope="session")
def crumble_bin() -> Path:
    """The command line: $CRUMBLE_BIN, else target/debug/crumble of the repository
    (scripts/ci/python.sh builds it)."""
    p = Path(os.environ.get("CRUMBLE_BIN", REPO / "target" / "debug" / "crumble")).resolve()
    if not p.exists():
        pytest.fail(f"{p}: no crumble binary; build it (cargo build --profile test) or set CRUMBLE_BIN")
    return p


def cli(bin_: Path, *args, cwd=None, check=True) -> subprocess.CompletedProcess:
    r = subprocess.run([str(bin_), *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if check and r.returncode != 0:
        raise AssertionError(f"crumble {' '.join(map(str, args))} failed ({r.returncode}):\n{r.stderr}")
    return r
