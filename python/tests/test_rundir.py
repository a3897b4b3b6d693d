"""RunDir's readers against what the files must say, and in-memory stepping against a run.

Independent checks (each recomputed in numpy from the snapshot alone, by the definitions
of docs/run-directory.md, not by crumble's code):
- lattice: the boolean array holds `particles` sites; its column heights (top occupied
  row + 1) average to `height_mean_surface` and peak at `height_max`; twice the mean of
  (row + 0.5) over the particles is `height_2com`;
- off-lattice: one disc per row, twice the mean centre height is `height_2com`, every
  radius is inside the scene's truncated Gaussian, every x in [0, W);
- both: fragment masses conserve mass (sum of mass × count = particles or discs, each
  generation).
Consistency checks: the in-memory Simulation's packing and figures equal the run's
snapshot and generations.csv row of the same generation (the same code behind both).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import crumble
from conftest import SCENES

# The tables print shortest round-trip decimals, but numpy sums in another order than the
# library: agreement to this relative size is exact arithmetic up to rounding.
SUM_ORDER_RTOL = 1e-12


@pytest.fixture(scope="module")
def lattice_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("lat") / "run"
    s = crumble.Scene.from_file(SCENES / "lattice.ron").with_overrides(
        "particles=65536", "width=256", "mesh=16", "generations=12", "output.snapshot_every=4")
    return s, crumble.run(s, out=out, progress=False)


@pytest.fixture(scope="module")
def offlattice_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("off") / "run"
    s = crumble.Scene(discs=1500, width=60.0, mesh=10.0, generations=4, seed=3,
                      output={"snapshot_every": 2})
    return s, crumble.run(s, out=out, progress=False)


def test_lattice_snapshot_agrees_with_generations_csv(lattice_run):
    _, rd = lattice_run
    gens = rd.generations
    assert rd.snapshot_generations() == [0, 4, 8, 12]
    for g in rd.snapshot_generations():
        a = rd.snapshot(g)
        row = gens[gens.generation == g].iloc[0]
        assert a.dtype == bool and a.shape[1] == 256
        assert a.sum() == row.particles == 65536
        occupied = a.any(axis=0)
        top = a.shape[0] - np.argmax(a[::-1, :], axis=0)
        heights = np.where(occupied, top, 0)
        assert heights.mean() == pytest.approx(row.height_mean_surface, rel=SUM_ORDER_RTOL)
        assert heights.max() == row.height_max
        ys = np.nonzero(a)[0]
        assert 2 * (ys + 0.5).mean() == pytest.approx(row.height_2com, rel=SUM_ORDER_RTOL)


def test_offlattice_snapshot_agrees_with_generations_csv(offlattice_run):
    s, rd = offlattice_run
    gens = rd.generations
    assert rd.snapshot_generations() == [0, 2, 4]
    for g in rd.snapshot_generations():
        p = rd.snapshot(g)
        row = gens[gens.generation == g].iloc[0]
        assert len(p) == row.discs == 1500
        assert 2 * p.y.mean() == pytest.approx(row.height_2com, rel=SUM_ORDER_RTOL)
        # Gaussian of mean 1, 10 % sd, truncated at 2 sd: radii in [0.8, 1.2].
        assert p.r.min() >= 0.8 and p.r.max() <= 1.2
        assert (p.x >= 0).all() and (p.x < 60.0).all()
        assert set(p.rest) <= {"stable", "hanging", "jammed", "hooked", "frozen", "step_cap"}
        if g == 0:
            # Sedimented one by one: disc j is fragment j.
            assert (p.fragment == np.arange(1500)).all()
        else:
            assert p.fragment.min() == 0 and p.fragment.max() == row.fragments - 1


@pytest.mark.parametrize("which", ["lattice_run", "offlattice_run"])
def test_fragment_masses_conserve_mass(which, request):
    _, rd = request.getfixturevalue(which)
    fm = rd.fragment_masses
    assert list(fm.columns) == ["generation", "mass", "count"]
    total = (fm.mass * fm["count"]).groupby(fm.generation).sum()
    n = rd.generations.iloc[0, 1]
    assert (total == n).all() and list(total.index) == list(rd.generations.generation)


def test_summary_is_the_file(offlattice_run):
    _, rd = offlattice_run
    assert rd.summary == json.loads((rd.path / "summary.json").read_text())
    assert rd.summary["status"] == "finished" and rd.summary["model"] == "OffLattice"
    assert rd.finished and len(rd.generations) == 5
    assert rd.scene == offlattice_run[0]


@pytest.mark.parametrize("which", ["lattice_run", "offlattice_run"])
def test_simulation_in_memory_is_the_run(which, request):
    scene, rd = request.getfixturevalue(which)
    sim = crumble.Simulation(scene)
    gens = rd.generations
    last = gens.generation.max()
    for g in range(0, last + 1):
        if g > 0:
            sim.step()
        assert sim.generation == g
        row = gens[gens.generation == g].iloc[0]
        assert set(sim.figures) <= set(row.index)
        for k, v in sim.figures.items():
            assert v == row[k], (g, k)
        if g in rd.snapshot_generations():
            p, snap = sim.packing(), rd.snapshot(g)
            if scene.model == "Lattice":
                assert (p == snap).all()
            else:
                for k in ("x", "y", "r", "fragment", "rest"):
                    assert (getattr(p, k) == getattr(snap, k)).all(), k


def test_a_snapshot_index_that_is_not_an_integer_is_a_type_error(offlattice_run):
    # 2.7 was truncated to generation 2 and "2" parsed as it: both name no generation.
    _, rd = offlattice_run
    g = rd.snapshot_generations()[-1]
    for bad in (float(g) + 0.7, str(g), True, float(g)):
        with pytest.raises(TypeError, match="generation must be an integer"):
            rd.snapshot(bad)
    assert rd.snapshot(np.int64(g)).generation == g
