"""What the reader is told about a cell (issue 29, items 6 and 10): one spelling of the length unit,
the components whose curves were ignored named as the CAD browser shows them, notes on a tool model or
robot_base without geometry and on a part_* in a cell that grasps nothing, and FreeCAD's copies of a
step refused naming both (docs/cad-step.md §2, §3)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olpsim.cli import main
from olpsim.scene import load_cell
from olpsim.scene import step_writer as sw
from olpsim.scene.step_check import header_writer
from olpsim.scene.tree import canonical_unit

from _shared import fixtures_dir
from scene_cells import DOWN, T, tool, write

STEP_FIXTURES = fixtures_dir("step")
FREECAD = Path(__file__).resolve().parents[1] / "fixtures" / "freecad"


def _inspect(capsys, *args) -> tuple[int, str, str]:
    try:
        rc = main(["inspect", *map(str, args)])
    except SystemExit as e:
        rc = int(e.code or 0)
    out = capsys.readouterr()
    return rc, out.out, out.err


# --- item 10: units -------------------------------------------------------------------------------


@pytest.mark.parametrize("declared, unit", [
    ("INCH", "inch"), ("millimetre", "mm"), ("MILLIMETRE", "mm"), ("METRE", "m"), ("metre", "m"), ("MM", "mm"),
    ("centimetre", "cm"), ("FOOT", "ft"), ("micrometre", "um"), ("", "unknown"), ("Parsec", "parsec"),
])
def test_a_declared_unit_has_one_spelling(declared, unit):
    assert canonical_unit(declared) == unit


@pytest.mark.parametrize("name, unit", [("as1-oc-214.stp", "mm"), ("as1_pe_203.stp", "inch"),
                                        ("stp_multiple_shp_at_root.stp", "m")])
def test_inspect_json_spells_the_unit_one_way(name, unit, capsys):
    """Three writers, three spellings as OCCT reports them (millimetre, INCH, METRE): one each in --json."""
    rc, out, err = _inspect(capsys, STEP_FIXTURES / name, "--json")
    assert rc == 0, err
    assert json.loads(out)["unit"] == unit


# --- item 10: what was ignored --------------------------------------------------------------------


def test_ignored_curves_are_named_as_the_cad_browser_shows_them(capsys):
    """Creo's AS1 (inch) holds datum axes beside its solids: OCCT splits each part into an invented
    ``=>[0:1:1:4]`` label; the user sees the part (``AS1_PE_ASM/PLATE``), and only its curves were ignored."""
    rc, out, err = _inspect(capsys, STEP_FIXTURES / "as1_pe_203.stp", "--json")
    assert rc == 0, err
    ignored = json.loads(out)["ignored"]
    assert len(ignored) == 18 and ignored[0] == {"component": "AS1_PE_ASM/PLATE", "curves": 7, "points": 0}
    assert not any("=>[" in i["component"] for i in ignored)
    rc, out, err = _inspect(capsys, STEP_FIXTURES / "as1_pe_203.stp")
    (line,) = [ln for ln in out.splitlines() if ln.startswith("ignored:")]
    assert "18 component(s)" in line and "only those" in line and "AS1_PE_ASM/PLATE (7 curves)" in line
    assert "=>[" not in line and "BOLT (1 curve) ×6" in line


def test_a_sketch_beside_the_cell_is_ignored_by_its_name(tmp_path, capsys):
    def build(w):
        w.add("step_1", tool(w), T((300, 0, 200), DOWN))
        sketch = w.assembly("layout")
        w.add("sketch_1", w.part("sketch_1", sw.compound(sw.line((0, 0, 0), (50, 0, 0)), sw.vertex((9, 9, 9)))),
              parent=sketch)
        w.add("layout", sketch)

    rc, out, err = _inspect(capsys, write(tmp_path, build), "--json")
    assert rc == 0, err
    assert json.loads(out)["ignored"] == [{"component": "cell/layout/sketch_1", "curves": 1, "points": 1}]


# --- item 10: notes -------------------------------------------------------------------------------


def _empty(w, name: str):
    """A component with no geometry at all (an empty assembly, as a CAD package writes a bare frame)."""
    return w.assembly(name)


def test_a_tool_model_and_a_robot_base_without_geometry_get_a_note(tmp_path):
    def build(w):
        w.add("robot_base", _empty(w, "robot_base"), T((0, 0, 100)))
        w.add("step_1", tool(w), T((300, 0, 200), DOWN))
        w.add("step_2", _empty(w, "step_2"), T((300, 100, 200), DOWN))

    c = load_cell(write(tmp_path, build))
    assert [s.name for s in c.steps] == ["step_1", "step_2"] and c.robot_base is not None
    assert [(n.code, n.where) for n in c.notes] == [("no_geometry", "cell/step_2"), ("no_geometry", "cell/robot_base")]
    # (step_1 has its work point)


def test_a_part_in_a_cell_that_grasps_nothing_gets_a_note_naming_the_rule(tmp_path):
    def build(w, ops=""):
        w.add(f"step_1{ops}", tool(w), T((300, 0, 200), DOWN))
        w.add("part_0042", w.part("part_0042", sw.box(40, 40, 40)), T((500, 300, 0)))

    c = load_cell(write(tmp_path, build))
    (note,) = c.notes
    assert (note.code, note.where) == ("part_by_name", "cell/part_0042")
    # a cell whose step grasps (operation A): its parts are meant
    d = tmp_path / "grasping"
    d.mkdir()
    assert load_cell(write(d, lambda w: build(w, "A"))).notes == ()


# --- item 6: FreeCAD's copies ----------------------------------------------------------------------


def test_freecads_header_is_read():
    assert header_writer(FREECAD / "decorated.step") == "FreeCAD"
    assert header_writer(STEP_FIXTURES / "as1_pe_203.stp").startswith("PRO/ENGINEER")
    assert header_writer(STEP_FIXTURES / "stp_multiple_shp_at_root.stp") == ""


@pytest.mark.parametrize("name, copy", [("copied", "step_004"), ("copied_label", "step_3001")])
def test_a_freecad_copy_of_a_step_is_refused_naming_both(name, copy, capsys):
    """Files FreeCAD wrote (tools/make_freecad_cells.py): FreeCAD 0.20 labels its copy of step_3 step_004
    (and the copy's body step_3_body001); the issue's FreeCAD labelled it step_3001."""
    rc, out, err = _inspect(capsys, FREECAD / f"{name}.step")
    assert rc == 2 and out == ""
    (line,) = err.splitlines()
    assert f"{name}/{copy}: '{copy}' is FreeCAD's copy of 'step_3' (at {name}/step_3" in line


def _copy_cell(tmp_path: Path, copy: str, freecad: bool) -> Path:
    def build(w):
        t = tool(w)
        w.add("step_1", t, T((300, -100, 200), DOWN))
        w.add("step_3", t, T((300, 100, 200), DOWN))
        w.add(copy, t, T((350, 100, 200), DOWN))

    d = tmp_path / f"{copy}_{freecad}"
    d.mkdir()
    path = write(d, build)
    if freecad:  # the header FreeCAD writes (its exporter is OCCT's)
        text = path.read_text()
        head, sep, rest = text.partition("'Open CASCADE STEP processor")
        rest = rest.split(",", 1)[0] + ",'FreeCAD'," + rest.split(",", 2)[2]
        path.write_text(head + sep + rest)
        assert header_writer(path) == "FreeCAD"
    return path


def test_only_a_file_freecad_wrote_reads_step_3001_as_a_copy(tmp_path, capsys):
    c = load_cell(_copy_cell(tmp_path, "step_3001", freecad=False))
    assert [s.number for s in c.steps] == [1, 3, 3001]  # another writer's step_3001 is step 3001
    rc, out, err = _inspect(capsys, _copy_cell(tmp_path, "step_3001", freecad=True))
    assert rc == 2 and "'step_3001' is FreeCAD's copy of 'step_3'" in err
    rc, out, err = _inspect(capsys, _copy_cell(tmp_path, "step_3002", freecad=True))
    assert rc == 2 and "'step_3002' is FreeCAD's copy of 'step_3'" in err
    assert len(load_cell(_copy_cell(tmp_path, "step_30", freecad=True)).steps) == 3  # not three digits
    rc, out, err = _inspect(capsys, _copy_cell(tmp_path, "step_2A001", freecad=True))
    assert rc == 2 and "'step_2A001' is FreeCAD's name for a copy of 'step_2A'" in err


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="'(),;\\ FREECADX0123456789", max_size=40), st.integers(0, 400))
def test_a_broken_header_never_breaks_the_reader(tmp_path_factory, junk, at):
    """header_writer reads any header a file may hold: the answer may be "", never an exception."""
    text = (FREECAD / "decorated.step").read_text()
    path = tmp_path_factory.mktemp("hdr") / "x.step"
    path.write_text(text[:at] + junk + text[at:])
    assert isinstance(header_writer(path), str)
