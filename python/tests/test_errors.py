"""Bad scenes raise crumble.SceneError (a ValueError) naming the field, with the message the
command line prints for the same scene.

Independent part: each bad value is chosen by hand against the rule of docs/scenes.md
(width a whole multiple of mesh; mesh >= 1 on the lattice; no field `foo`), and the test
states the field it must name. Consistency part: the message equals `crumble check`'s.
"""

from __future__ import annotations

import pytest

import crumble
from conftest import SCENES, cli


def test_scene_error_is_a_value_error_with_the_field():
    assert issubclass(crumble.SceneError, ValueError)
    with pytest.raises(crumble.SceneError) as e:
        # 61 / 20 = 3.05 portions: not a whole multiple.
        crumble.Scene(discs=100, width=61.0, mesh=20.0, generations=3)
    assert e.value.field == "width" and e.value.kind == "field"
    assert e.value.value == "61" and "multiple of mesh" in e.value.allowed
    assert "`width`" in str(e.value)


def test_unknown_field_is_named():
    with pytest.raises(crumble.SceneError) as e:
        crumble.Scene(discs=100, width=60.0, mesh=20.0, generations=3, foo=1)
    assert e.value.field == "foo" and e.value.kind == "parse"


def test_missing_required_field_is_named():
    with pytest.raises(crumble.SceneError) as e:
        crumble.Scene(discs=100, width=60.0, generations=3)
    assert e.value.field == "mesh"


def test_unknown_model_is_refused():
    with pytest.raises(crumble.SceneError) as e:
        crumble.Scene(model="Hexagonal", discs=10)
    assert e.value.field == "model"


def test_override_errors_name_the_field_and_leave_the_scene_as_it_was():
    s = crumble.Scene.from_file(SCENES / "lattice.ron")
    with pytest.raises(crumble.SceneError) as e:
        s.with_overrides(mesh=0)
    assert e.value.field == "mesh" and e.value.kind == "field"
    with pytest.raises(crumble.SceneError) as e:
        s.with_overrides("nofield=3")
    assert e.value.field == "nofield" and e.value.kind == "override"
    with pytest.raises(crumble.SceneError) as e:
        s.with_overrides("generations")
    assert e.value.kind == "override"
    assert s == crumble.Scene.from_file(SCENES / "lattice.ron")


@pytest.mark.parametrize("sets,field", [
    (["width=61"], "width"),
    (["mesh=0"], "mesh"),
    (["discs=0"], "discs"),
])
def test_message_is_the_command_lines(crumble_bin, sets, field):
    r = cli(crumble_bin, "check", SCENES / "default.ron",
            *[x for s in sets for x in ("--set", s)], check=False)
    assert r.returncode != 0
    with pytest.raises(crumble.SceneError) as e:
        crumble.Scene.from_file(SCENES / "default.ron").with_overrides(*sets)
    assert e.value.field == field
    assert str(e.value) in r.stderr, (str(e.value), r.stderr)


def test_bad_scene_file_names_the_file(tmp_path):
    p = tmp_path / "bad.ron"
    p.write_text("OffLattice(discs: 100, width: 60.0, mesh: 20.0, generations: 3, sead: 1)")
    with pytest.raises(crumble.SceneError) as e:
        crumble.Scene.from_file(p)
    assert e.value.field == "sead" and str(p) in str(e.value)


def test_zero_threads_is_refused_naming_the_argument(tmp_path):
    scene = crumble.Scene(discs=100, width=20.0, mesh=5.0, generations=1)
    with pytest.raises(ValueError, match="threads.*allowed >= 1"):
        crumble.run(scene, out=tmp_path / "r", progress=False, threads=0)
    assert not (tmp_path / "r").exists(), "nothing written"
