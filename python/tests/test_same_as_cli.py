"""A run, a sweep and an analysis from Python write the same files as the command line.

Consistency checks between the two front ends of one library (the Python package calls
the same run loop): they catch what the binding adds or loses (the overrides recorded in
scene.ron, a scene built from a dict instead of a file, the options passed), not the
physics. Files are compared to the byte, timing fields aside (conftest.normalised, the
rule of tests/cli/layout_outputs_unchanged.rs).
"""

from __future__ import annotations

import json

import pytest

import crumble
from conftest import SCENES, assert_same_tree, cli

CASES = [
    ("default.ron", ["discs=2500", "width=60.0", "generations=4"]),
    ("lattice.ron", ["particles=65536", "width=256", "generations=20"]),
]


@pytest.mark.parametrize("scene,sets", CASES, ids=[c[0] for c in CASES])
def test_run_from_python_writes_the_cli_files(tmp_path, crumble_bin, scene, sets):
    args = [x for s in sets for x in ("--set", s)]
    cli(crumble_bin, "run", SCENES / scene, "--out", tmp_path / "cli", "--quiet", *args)
    rd = crumble.run(crumble.Scene.from_file(SCENES / scene).with_overrides(*sets),
                     out=tmp_path / "py", progress=False)
    assert isinstance(rd, crumble.RunDir) and rd.summary["status"] == "finished"
    assert_same_tree(tmp_path / "cli", tmp_path / "py")


def test_keyword_overrides_are_the_set_strings(tmp_path, crumble_bin):
    # discs=2500, width=60.0 as keywords must be recorded as `--set discs=2500 --set width=60.0`.
    s = crumble.Scene.from_file(SCENES / "default.ron")
    assert s.with_overrides(discs=2500, width=60.0, generations=4).overrides == CASES[0][1]
    cli(crumble_bin, "run", SCENES / "default.ron", "--out", tmp_path / "cli", "--quiet",
        *[x for o in CASES[0][1] for x in ("--set", o)])
    crumble.run(s.with_overrides(discs=2500, width=60.0, generations=4), out=tmp_path / "py",
                progress=False)
    assert_same_tree(tmp_path / "cli", tmp_path / "py")


def test_scene_from_fields_runs_as_the_same_ron_file(tmp_path, crumble_bin):
    fields = dict(discs=800, width=40.0, mesh=10.0, generations=3, seed=5,
                  radius={"Uniform": {"min": 0.9, "max": 1.1}}, output={"snapshot_every": 1})
    ron = ("OffLattice(discs: 800, width: 40.0, mesh: 10.0, generations: 3, seed: 5, "
           "radius: Uniform(min: 0.9, max: 1.1), output: (snapshot_every: 1))")
    (tmp_path / "s.ron").write_text(ron)
    assert crumble.Scene(**fields) == crumble.Scene.from_file(tmp_path / "s.ron")
    assert crumble.Scene.from_dict({"OffLattice": fields}) == crumble.Scene(**fields)
    cli(crumble_bin, "run", tmp_path / "s.ron", "--out", tmp_path / "cli", "--quiet")
    crumble.run(crumble.Scene(model="OffLattice", **fields), out=tmp_path / "py", progress=False)
    assert_same_tree(tmp_path / "cli", tmp_path / "py")


SWEEP = """Sweep(
    base: Lattice(particles: 16384, width: 256, mesh: 8, generations: 1),
    meshes: [8.0, 16.0, 32.0],
    seeds: Count(2),
    generations: Fixed(30),
)
"""


def test_sweep_and_analyse_from_python_write_the_cli_files(tmp_path, crumble_bin, monkeypatch):
    (tmp_path / "sweep.ron").write_text(SWEEP)
    # The same relative directory in both, so that the recorded commands are the same.
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    cli(crumble_bin, "sweep", tmp_path / "sweep.ron", "--out", "sweep", "--jobs", "2",
        "--quiet", cwd=tmp_path / "a")
    cli(crumble_bin, "analyse", "sweep", cwd=tmp_path / "a")
    monkeypatch.chdir(tmp_path / "b")
    r = crumble.sweep(tmp_path / "sweep.ron", "sweep", jobs=2, progress=False)
    assert sorted(r["ran"]) == sorted(str(p.relative_to(tmp_path / "a" / "sweep"))
                                      for p in (tmp_path / "a" / "sweep").glob("lattice/mesh_*/seed_*"))
    assert r["skipped"] == []
    a = crumble.analyse("sweep")
    assert a == json.loads((tmp_path / "b" / "sweep" / "analysis.json").read_text())
    assert_same_tree(tmp_path / "a" / "sweep", tmp_path / "b" / "sweep")
    # A second sweep finds every run finished.
    again = crumble.sweep(tmp_path / "sweep.ron", "sweep", jobs=2, progress=False)
    assert again["ran"] == [] and sorted(again["skipped"]) == sorted(r["ran"])


def test_structure_from_python_writes_the_cli_files(tmp_path, crumble_bin):
    sets = ["discs=2500", "width=60.0", "generations=4"]
    for d in ("cli", "py"):
        cli(crumble_bin, "run", SCENES / "default.ron", "--out", tmp_path / d, "--quiet",
            *[x for s in sets for x in ("--set", s)])
    cli(crumble_bin, "structure", tmp_path / "cli", "--generations", "2..4")
    r = crumble.structure(tmp_path / "py", generations="2..4")
    assert r == json.loads((tmp_path / "py" / "structure" / "structure.json").read_text())
    # The scene snapshots generations 0 and 4 only: 2..4 selects the last.
    assert r["generations"] == [4]
    assert_same_tree(tmp_path / "cli" / "structure", tmp_path / "py" / "structure")


def test_threads_change_no_file_and_are_recorded(tmp_path, crumble_bin):
    """``threads`` is ``--threads``: Python's runs on 1 and 2 worker threads write the
    files of the command line's 1-thread run (timing fields aside), and each
    summary.json's ``timing.threads`` is the count asked for."""
    sets = ["discs=2500", "width=60.0", "generations=4"]
    args = [x for s in sets for x in ("--set", s)]
    cli(crumble_bin, "run", SCENES / "default.ron", "--out", tmp_path / "cli", "--quiet",
        "--threads", "1", *args)
    scene = crumble.Scene.from_file(SCENES / "default.ron").with_overrides(*sets)
    for n in (1, 2):
        rd = crumble.run(scene, out=tmp_path / f"py{n}", progress=False, threads=n)
        assert rd.summary["timing"]["threads"] == n
        assert_same_tree(tmp_path / "cli", tmp_path / f"py{n}")
