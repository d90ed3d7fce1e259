"""The FreeCAD add-on, with real FreeCAD (Debian's freecad-python3; .ci/run installs it).

One ``freecadcmd`` run plays tests/freecad/headless_scenario.py (build a cell from FreeCAD
primitives, verify, move a tool model behind a wall, repair, emit) and writes what it saw into a
JSON file; the tests below assert on that file and compare it with the command line run on the
STEP files FreeCAD exported.
"""

import ast
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from olpsim.cli import main
from olpsim.cli.freecad_cmd import ADDON, mod_dir

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import make_cell_keys  # noqa: E402

FREECADCMD = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")


def _freecad_env(home: Path, out: Path) -> dict:
    """FreeCAD's environment: a fresh home (its Mod folder holds the add-on) and no olpsim on PATH."""
    return {"HOME": str(home), "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "OLPSIM_SCENARIO_OUT": str(out),
            "OLPSIM_ROBOTS": os.environ["OLPSIM_ROBOTS"], "OLPSIM_TESTS_FREECAD": str(ROOT / "tests" / "freecad")}


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    home = tmp_path_factory.mktemp("home")
    env = {**os.environ, "HOME": str(home), "PYTHONPATH": str(ROOT)}
    env.pop("XDG_DATA_HOME", None)
    r = subprocess.run([sys.executable, "-m", "olpsim", "freecad", "install", "--json"], capture_output=True,
                       text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    return home, json.loads(r.stdout)


@pytest.fixture(scope="module")
def scenario(installed, tmp_path_factory):
    if FREECADCMD is None:
        pytest.fail("freecadcmd not found: apt-get install freecad-python3 (.ci/run does)")
    home, _ = installed
    run = tmp_path_factory.mktemp("scenario")
    out = run / "result.json"
    r = subprocess.run([FREECADCMD, str(ROOT / "tests" / "freecad" / "headless_scenario.py")], cwd=run,
                       env=_freecad_env(home, out), capture_output=True, text=True, timeout=600)
    assert out.is_file(), f"the scenario wrote no result (exit {r.returncode}): {r.stdout[-2000:]} {r.stderr[-2000:]}"
    d = json.loads(out.read_text())
    assert d.get("done"), d.get("error")
    return d


def _cli_json(capsys, *argv):
    code = main(list(argv))
    out, _ = capsys.readouterr()
    return code, json.loads(out)


def test_install_writes_the_addon_manager_layout(installed):
    home, said = installed
    dest = home / ".local" / "share" / "FreeCAD" / "Mod" / "olpsim"
    assert Path(said["addon"]) == dest
    xml = (dest / "package.xml").read_text()
    assert "<content>" in xml and "<workbench>" in xml and "<classname>OlpsimWorkbench</classname>" in xml
    for name in ("Init.py", "InitGui.py", "olpsim_freecad/__init__.py", "olpsim_freecad/olpsim.svg",
                 "olpsim_freecad/cell_keys.json"):
        assert (dest / name).is_file(), name
    rec = json.loads((dest / "olpsim_freecad" / "installed.json").read_text())
    assert rec["command"] == [sys.executable, "-m", "olpsim"] and Path(rec["pythonpath"]) == ROOT


def test_the_mod_folder_is_resolved_as_freecad_does():
    assert mod_dir({"XDG_DATA_HOME": "/x/data", "HOME": "/h"}) == Path("/x/data/FreeCAD/Mod")
    assert mod_dir({"HOME": "/h"}) == Path("/h/.local/share/FreeCAD/Mod")
    assert mod_dir({"XDG_DATA_HOME": "", "HOME": "/h"}) == Path("/h/.local/share/FreeCAD/Mod")


def test_the_addon_imports_only_the_standard_library_and_freecad():
    freecad = {"FreeCAD", "FreeCADGui", "Import", "Part", "Mesh", "PySide", "olpsim_freecad"}
    allowed = set(sys.stdlib_module_names) | freecad
    for p in ADDON.rglob("*.py"):
        for n in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            names = [a.name for a in n.names] if isinstance(n, ast.Import) else (
                [n.module] if isinstance(n, ast.ImportFrom) and n.level == 0 and n.module else [])
            for name in names:
                assert name.split(".")[0] in allowed, f"{p.relative_to(ROOT)} imports {name}"


def test_cell_keys_are_the_documented_ones():
    assert (ADDON / "olpsim_freecad" / "cell_keys.json").read_text(encoding="utf-8") == make_cell_keys.text(), (
        "run python tools/make_cell_keys.py")


def test_the_addon_runs_in_freecad_without_olpsim_or_numpy(scenario, installed):
    home, _ = installed
    assert scenario["imports_olpsim"] is False
    assert scenario["module_file"].startswith(str(home))


def test_settings_hold_every_key_with_its_documentation(scenario):
    assert {k["key"].replace(".", "_") for k in make_cell_keys.keys()} <= set(scenario["settings_props"])
    assert "TCP speed of linear moves" in scenario["tooltip"] and "default: 100" in scenario["tooltip"]


def _same_as_cli(capsys, mine: dict, folder: str) -> dict:
    code, cli = _cli_json(capsys, "verify", folder, "--json")
    assert code == (0 if cli["ok"] else 1)
    ours = json.loads(json.dumps(mine))
    for f in ours["findings"]:
        assert "freecad_objects" in f
        del f["freecad_objects"]
    assert {k: v for k, v in ours.items() if k != "cell"} == {k: v for k, v in cli.items() if k != "cell"}
    return cli


def test_verify_returns_what_verify_json_says(scenario, capsys):
    assert scenario["verify_pass"]["ok"] is True
    _same_as_cli(capsys, scenario["verify_pass"], scenario["kept"]["pass"])


def test_a_tool_model_behind_the_wall_is_a_collision_naming_the_wall(scenario, capsys):
    fail = scenario["verify_fail"]
    assert fail["ok"] is False
    coll = [f for f in fail["findings"] if f["kind"] == "collision"]
    assert coll and "obstacle/wall" in coll[0]["bodies"]
    assert {"Name": "Box", "Label": "wall"} in coll[0]["freecad_objects"]
    assert {"Name": "step_2", "Label": "step_2"} in coll[0]["freecad_objects"]
    _same_as_cli(capsys, fail, scenario["kept"]["fail"])


def test_an_error_carries_olpsims_message_and_changes_nothing(scenario):
    e = scenario["error_raised"]
    assert e is not None and e["status"] == 2 and e["error"]["code"] == "bad_input"
    assert "unknown robot 'no_such_robot'" in e["message"] and e["error"]["file"].endswith("cell.toml")
    assert scenario["unchanged_after_error"] is True


def test_a_dead_worker_is_an_error_and_the_next_call_starts_another(scenario):
    e = scenario["worker_died"]
    assert e is not None and e["status"] == 3 and e["error"]["code"] == "worker_died"
    assert "the olpsim worker ended" in e["message"] and scenario["unchanged_after_death"] is True
    assert scenario["verify_repaired"]["ok"] is True  # asked of a new worker


def test_settings_are_saved_with_the_document(scenario):
    assert scenario["settings_reloaded"] == {"program_name": "FCCELL", "verify_replay": "false"}


def test_repair_inserts_vias_and_the_cell_then_passes(scenario, capsys):
    rep = scenario["repair"]
    assert rep["ok"] is True and rep["inserted"] and all(v["Label"].startswith("via_2_") for v in rep["inserted"])
    assert [v["Label"] for v in rep["inserted"]] == [n for n in scenario["labels_after_repair"]
                                                     if n.count("_") == 2]
    assert scenario["verify_repaired"]["ok"] is True
    _same_as_cli(capsys, scenario["verify_repaired"], scenario["kept"]["repaired"])


def _targets(text: str) -> list[str]:
    return [s.strip() for s in text.splitlines() if "robtarget" in s or "jointtarget" in s]


def test_emit_writes_the_targets_olpsim_emit_writes(scenario, tmp_path, capsys):
    em = scenario["emit"]
    assert em["ok"] is True and em["language"] == "rapid"
    assert [Path(p).name for p in em["files"]] == ["FCCELL.mod"]
    code, cli = _cli_json(capsys, "emit", scenario["kept"]["repaired"], "--out", str(tmp_path), "--json")
    assert code == 0
    mine = _targets(Path(em["files"][0]).read_text())
    assert mine and mine == _targets((tmp_path / "FCCELL.mod").read_text())


def test_emit_of_a_failing_cell_writes_nothing(scenario):
    assert scenario["emit_fail"] == {"ok": False, "files": [], "written": []}


def test_tag_checks_the_naming_rules(scenario):
    assert "step_2 is labelled so already" in scenario["tag_duplicate"]
    assert "FreeCAD's copy of step_1" in scenario["tag_copy"]
    assert scenario["tag_frame"] == "frame_fix"


def test_a_second_verify_costs_a_fraction_of_the_first(scenario):
    assert scenario["t_second_s"] <= 0.5 * scenario["t_first_s"]


def test_the_worker_runs_in_olpsims_python_not_freecads():
    import importlib.util

    spec = importlib.util.spec_from_file_location("ofc_worker", ADDON / "olpsim_freecad" / "worker.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # the module needs no FreeCAD
    rec = {"command": ["/venv/bin/python", "-m", "olpsim"], "pythonpath": "/src"}
    env = mod.worker_env({"PYTHONPATH": "/freecad/lib", "PYTHONHOME": "/freecad", "HOME": "/h",
                          "LD_LIBRARY_PATH": "/usr/local/lib"}, rec)
    assert env == {"PYTHONPATH": "/src", "HOME": "/h", "LD_LIBRARY_PATH": "/usr/local/lib"}
    appimage = mod.worker_env({"APPIMAGE": "/x.AppImage", "LD_LIBRARY_PATH": "/tmp/.mount/usr/lib"}, rec)
    assert "LD_LIBRARY_PATH" not in appimage


def test_install_replaces_its_own_addon_and_nothing_else(tmp_path, capsys):
    assert main(["freecad", "install", "--mod-dir", str(tmp_path / "Mod")]) == 0
    (tmp_path / "Mod" / "olpsim" / "stale.txt").write_text("from an older install")
    assert main(["freecad", "install", "--mod-dir", str(tmp_path / "Mod")]) == 0
    assert not (tmp_path / "Mod" / "olpsim" / "stale.txt").exists()
    assert (tmp_path / "Mod" / "olpsim" / "package.xml").is_file()
    other = tmp_path / "Other"
    (other / "olpsim").mkdir(parents=True)
    (other / "olpsim" / "mine.txt").write_text("a user's folder")
    capsys.readouterr()
    assert main(["freecad", "install", "--mod-dir", str(other), "--json"]) == 2
    assert "is not the olpsim add-on" in json.loads(capsys.readouterr().out)["error"]["message"]
    assert sorted(p.name for p in (other / "olpsim").iterdir()) == ["mine.txt"]
