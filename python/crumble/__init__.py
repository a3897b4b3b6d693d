"""crumble from Python: scenes, runs, run directories, sweeps and in-memory stepping.

The Rust library does the work (``crumble._crumble``): scenes are parsed, overridden and
validated by the same code as ``crumble run``; ``run`` is ``crumble run``'s run loop; the
readers of a run directory here are plain pandas/numpy readers of its files, whose format
is documented in docs/run-directory.md. The API is documented in docs/python.md.
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

import numpy as np

from . import _crumble
from ._crumble import RunError, SceneError

__all__ = [
    "Scene",
    "SceneError",
    "RunError",
    "RunDir",
    "Snapshot",
    "Simulation",
    "run",
    "resume",
    "sweep",
    "analyse",
    "structure",
]

__version__ = _crumble.__version__

PathLike = Union[str, "os.PathLike[str]"]

#: The models a scene may name (the RON file's first word).
MODELS = ("OffLattice", "Lattice")


def _ron(value: Any) -> str:
    """A Python value as the RON text of ``--set key=VALUE``.

    ``str`` is taken as RON already (``'File("p.csv")'``,
    ``"Gaussian(mean: 1.0, rel_sd: 0.1)"``); numbers, booleans, ``None``, lists and
    tuples are written out; a float that is whole keeps its ``.0``.  (``"Periodic"``,
    ``"Sedimentation"``, ``'Uniform(min: 0.9, max: 1.1)'`` are RON as they stand.)
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            # Passed on, for the scene's validation to name the field.
            return "inf" if v > 0 else ("-inf" if v < 0 else "NaN")
        return repr(v)
    if value is None:
        return "None"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_ron(v) for v in value) + "]"
    if isinstance(value, os.PathLike):
        return json.dumps(os.fspath(value))
    if isinstance(value, str):
        return value
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a scene value")


class Scene:
    """A scene: what a run simulates, validated by crumble's own code.

    ``Scene(model="OffLattice", discs=2000, width=60.0, mesh=20.0, generations=5)``
    builds one from its fields (``model`` defaults to ``"OffLattice"``; the other
    fields and their defaults are those of a scene file, docs/scenes.md). Values are the
    scene's JSON form: numbers, booleans, strings for unit variants (``"Sedimentation"``), and
    one-key dicts for the others (``{"File": "packing.csv"}``,
    ``{"Gaussian": {"mean": 1.0, "rel_sd": 0.1}}``).  ``Scene.from_file(path)`` reads a
    RON file, ``Scene.from_dict(d)`` a dict (either ``{"OffLattice": {...}}`` or the
    fields with a ``"model"`` key). Bad input raises :class:`SceneError`.
    """

    __slots__ = ("_inner",)

    def __init__(self, model: str = "OffLattice", **fields: Any) -> None:
        if model not in MODELS:
            err = SceneError(
                f"scene field `model` = {model!r} is out of range: allowed one of {', '.join(MODELS)}"
            )
            err.kind, err.field, err.value, err.allowed = "field", "model", repr(model), " or ".join(MODELS)
            raise err
        text = json.dumps({model: fields}, default=_json_default)
        self._inner = _crumble.scene_from_json(text)

    @classmethod
    def _wrap(cls, inner: Any) -> "Scene":
        s = cls.__new__(cls)
        s._inner = inner
        return s

    @classmethod
    def from_file(cls, path: PathLike) -> "Scene":
        """A RON scene file, read as ``crumble run FILE`` reads it."""
        return cls._wrap(_crumble.scene_from_file(os.fspath(path)))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Scene":
        """``{"OffLattice": {...}}`` / ``{"Lattice": {...}}`` (what :meth:`to_dict` gives),
        or the fields with a ``"model"`` key."""
        d = dict(d)
        if len(d) == 1 and next(iter(d)) in MODELS:
            (model, fields), = d.items()
            return cls(model, **dict(fields))
        return cls(**d)

    @classmethod
    def from_ron(cls, text: str) -> "Scene":
        """A scene from RON text (a scene file's contents)."""
        import tempfile

        with tempfile.TemporaryDirectory() as d:
            p = Path(d) / "scene.ron"
            p.write_text(text)
            return cls.from_file(p)

    @classmethod
    def default(cls) -> "Scene":
        """The embedded default scene (``crumble run`` without a scene)."""
        return cls._wrap(_crumble.default_scene())

    def with_overrides(self, *assignments: str, **fields: Any) -> "Scene":
        """The scene with overrides applied exactly as ``crumble run --set`` applies
        them: ``"key=value"`` strings (value in RON, ``"output.snapshot_every=5"``) and/or
        keyword arguments (``discs=1000, width=60.0``; a ``str`` value is RON). All are
        applied, then the scene is validated once. The overrides are recorded in the run
        directory's ``scene.ron`` as the command line records ``--set``."""
        sets = list(assignments) + [f"{k}={_ron(v)}" for k, v in fields.items()]
        for a in assignments:
            if not isinstance(a, str):
                raise TypeError(f"an override is a 'key=value' string, got {a!r}")
        return Scene._wrap(self._inner.with_overrides(sets))

    @property
    def model(self) -> str:
        """``"OffLattice"`` or ``"Lattice"``."""
        return self._inner.model

    @property
    def overrides(self) -> List[str]:
        """The ``key=value`` overrides this scene was made with."""
        return list(self._inner.overrides)

    def to_ron(self) -> str:
        """The resolved scene as RON (what ``scene.ron`` holds, without its comments)."""
        return self._inner.to_ron()

    def to_dict(self) -> Dict[str, Any]:
        """The resolved scene as a dict: ``{"OffLattice": {...fields...}}``."""
        return json.loads(self._inner.to_json())

    @property
    def fields(self) -> Dict[str, Any]:
        """The resolved fields (defaults filled in)."""
        return next(iter(self.to_dict().values()))

    def check(self) -> float:
        """What ``crumble check`` checks (packing file, memory); returns the memory
        estimate in bytes."""
        return self._inner.check()

    def __getitem__(self, key: str) -> Any:
        return self.fields[key]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and self._inner == other._inner

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v!r}" for k, v in self.fields.items())
        return f"Scene(model={self.model!r}, {fields})"


def _index(value: Any, name: str) -> int:
    """An index given from Python as an integer (int or numpy integer, not bool): a float
    or a string is a TypeError, never truncated or parsed into another index."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, not {type(value).__name__} ({value!r})")
    return int(value)


def _json_default(v: Any) -> Any:
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    if isinstance(v, os.PathLike):
        return os.fspath(v)
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a scene value")


class Snapshot:
    """An off-lattice snapshot (``packing_NNNN.csv``): numpy arrays ``x``, ``y``, ``r``
    (float64, mean radii), ``fragment`` (int64, -1 for a given disc) and ``rest`` (str),
    one entry per disc in the order the discs joined the packing."""

    __slots__ = ("generation", "x", "y", "r", "fragment", "rest")

    def __init__(self, generation: int, x: np.ndarray, y: np.ndarray, r: np.ndarray,
                 fragment: np.ndarray, rest: np.ndarray) -> None:
        self.generation = generation
        self.x, self.y, self.r, self.fragment, self.rest = x, y, r, fragment, rest

    def __len__(self) -> int:
        return len(self.x)

    def __repr__(self) -> str:
        return f"Snapshot(generation={self.generation}, discs={len(self)})"


class RunDir:
    """A run directory (docs/run-directory.md), read with pandas and numpy."""

    def __init__(self, path: PathLike) -> None:
        self.path = Path(path)
        if not self.path.is_dir():
            raise FileNotFoundError(f"{self.path}: not a run directory")

    def __repr__(self) -> str:
        return f"RunDir({str(self.path)!r})"

    def _csv(self, name: str):
        import pandas as pd

        return pd.read_csv(self.path / name)

    @property
    def generations(self):
        """``generations.csv`` as a pandas DataFrame (one row per generation)."""
        return self._csv("generations.csv")

    @property
    def fragment_masses(self):
        """``fragment_masses.csv`` (``generation, mass, count``) as a DataFrame."""
        return self._csv("fragment_masses.csv")

    @property
    def summary(self) -> Dict[str, Any]:
        """``summary.json`` as a dict (``status`` is ``"finished"`` or ``"interrupted"``)."""
        return json.loads((self.path / "summary.json").read_text())

    @property
    def scene(self) -> Scene:
        """The resolved scene the run recorded (``scene.ron``)."""
        return Scene.from_file(self.path / "scene.ron")

    @property
    def model(self) -> str:
        return self.summary.get("model", "OffLattice")

    @property
    def finished(self) -> bool:
        return (self.path / "summary.json").exists() and self.summary.get("status") == "finished"

    def snapshot_generations(self) -> List[int]:
        """The generations with a snapshot, ascending."""
        pat = re.compile(r"^(?:packing|lattice)_(\d+)\.(?:csv|bin)$")
        gens = {int(m.group(1)) for f in os.listdir(self.path) if (m := pat.match(f))}
        return sorted(gens)

    def snapshot(self, generation: Optional[int] = None):
        """The snapshot of ``generation`` (default: the last one): an off-lattice
        :class:`Snapshot`, or for the lattice a boolean numpy array of shape
        ``(rows, width)``, ``[y, x]``, row 0 the floor."""
        if generation is None:
            gens = self.snapshot_generations()
            if not gens:
                raise FileNotFoundError(f"{self.path}: no snapshot")
            generation = gens[-1]
        g = _index(generation, "generation")
        lat = self.path / f"lattice_{g:04}.bin"
        if lat.exists():
            return _lattice_array(*_crumble.read_lattice(str(lat)))
        csv = self.path / f"packing_{g:04}.csv"
        if not csv.exists():
            raise FileNotFoundError(
                f"{self.path}: no snapshot of generation {g}; snapshots: {self.snapshot_generations()}"
            )
        import pandas as pd

        df = pd.read_csv(csv, dtype={"x": "float64", "y": "float64", "r": "float64",
                                     "fragment": "int64", "rest": "str"}, keep_default_na=False)
        return Snapshot(g, df["x"].to_numpy(), df["y"].to_numpy(), df["r"].to_numpy(),
                        df["fragment"].to_numpy(), df["rest"].to_numpy(dtype=str))


def _lattice_array(width: int, rows: int, sites: bytes) -> np.ndarray:
    return np.frombuffer(sites, dtype=np.uint8).reshape(rows, width).astype(bool)


def _scene_of(scene_or_path: Union[Scene, PathLike]) -> Scene:
    if isinstance(scene_or_path, Scene):
        return scene_or_path
    if isinstance(scene_or_path, Mapping):
        return Scene.from_dict(scene_or_path)
    return Scene.from_file(scene_or_path)


def run(scene_or_path: Union[Scene, PathLike, Mapping[str, Any]], out: PathLike, *,
        progress: bool = True, force: bool = False, threads: Optional[int] = None) -> RunDir:
    """``crumble run``: run a scene (a :class:`Scene`, a RON file's path or a dict) into
    the run directory ``out``; returns it as a :class:`RunDir`. ``progress`` shows the
    command line's progress bar on stderr; ``force`` replaces a different run found in
    ``out``; ``threads`` is ``--threads`` (worker threads, >= 1; default all cores; the
    results do not depend on it). The same run found finished there is returned as it is.

    Ctrl-C (KeyboardInterrupt) stops the run at the end of the generation it is in, with
    a checkpoint, as SIGINT does to ``crumble run``; :func:`resume` continues it."""
    scene = _scene_of(scene_or_path)
    _crumble.run(scene._inner, os.fspath(out), quiet=not progress, force=force,
                 threads=threads)
    return RunDir(out)


def resume(path: PathLike, *, progress: bool = True, threads: Optional[int] = None) -> RunDir:
    """``crumble run --resume DIR``: continue an interrupted run from its checkpoint
    (``threads`` as in :func:`run`)."""
    _crumble.resume(os.fspath(path), quiet=not progress, threads=threads)
    return RunDir(path)


def sweep(sweep_file: PathLike, out: PathLike, *, jobs: Optional[int] = None,
          shard: Optional[str] = None, progress: bool = True) -> Dict[str, Any]:
    """``crumble sweep FILE --out OUT``: returns ``{"out", "ran", "skipped"}`` (run
    directories relative to ``out``). Interruptible by Ctrl-C as ``crumble sweep``."""
    return json.loads(_crumble.sweep(os.fspath(sweep_file), os.fspath(out), jobs=jobs,
                                     shard=shard, quiet=not progress))


def analyse(sweep_dir: PathLike, *, out: Optional[PathLike] = None,
            partial: bool = False) -> Dict[str, Any]:
    """``crumble analyse DIR``: fits a sweep against the paper; returns ``analysis.json``
    as a dict (REPORT.md, tables/ and plots/ are written as by the command)."""
    return json.loads(_crumble.analyse(os.fspath(sweep_dir),
                                       None if out is None else os.fspath(out), partial))


def structure(run_dir: PathLike, *, generations: Union[int, str, None] = None,
              contact_tol: Optional[float] = None) -> Dict[str, Any]:
    """``crumble structure RUNDIR``: structure measures of an off-lattice run's
    snapshots (``generations``: a generation or ``"a..b"``; default the last); returns
    ``structure/structure.json`` as a dict."""
    g = None if generations is None else str(generations)
    return json.loads(_crumble.structure(os.fspath(run_dir), g, contact_tol))


class Simulation:
    """A simulation in memory, for small studies: no files. Generation 0 is built at
    construction; :meth:`step` builds the next with the same code and seeded streams as
    :func:`run`, so generation g here is generation g of a run of the same scene.

    ``packing()`` gives the current state: an off-lattice :class:`Snapshot`, or a lattice
    boolean array ``[y, x]``; ``figures`` the current generation's figures of
    ``generations.csv`` (those not read off the clock) as a dict."""

    def __init__(self, scene: Union[Scene, PathLike, Mapping[str, Any]]) -> None:
        self.scene = _scene_of(scene)
        self._inner = _crumble._Simulation(self.scene._inner)

    @property
    def generation(self) -> int:
        return self._inner.generation

    @property
    def figures(self) -> Dict[str, float]:
        return _figures(self._inner.figures())

    def step(self, n: int = 1) -> Dict[str, float]:
        """Build ``n`` more generations; returns the figures of the last."""
        if n < 1:
            raise ValueError(f"n = {n}: allowed >= 1")
        for _ in range(n):
            f = self._inner.step()
        return _figures(f)

    def packing(self):
        p = self._inner.packing()
        if self.scene.model == "Lattice":
            return _lattice_array(*p)
        xyr, frag, rest = p
        a = np.frombuffer(xyr, dtype="<f8").reshape(-1, 3)
        return Snapshot(self.generation, a[:, 0].copy(), a[:, 1].copy(), a[:, 2].copy(),
                        np.frombuffer(frag, dtype="<i4").astype(np.int64),
                        np.array(rest, dtype=str))


def _figures(pairs: Iterable) -> Dict[str, float]:
    # Counts and generation numbers come as ints, reals as floats: the kinds of the
    # model's observable table (src/run/observables/).
    return dict(pairs)
