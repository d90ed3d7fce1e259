"""``olpsim emit``: exit 0 with the program and report.json, 1 with the report and no program,
2 for a language the robot does not speak or a file in the way that olpsim did not write."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from olpsim.cli import main

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"
PICK = ROOT / "examples" / "pick_place"


@pytest.fixture(autouse=True)
def _epoch(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1767225600")


@pytest.fixture(scope="module")
def failing_cell(tmp_path_factory):
    """pick_place with a clearance it cannot keep (its smallest clearance is 15 mm)."""
    d = tmp_path_factory.mktemp("failing")
    shutil.copy(PICK / "cell.step", d / "cell.step")
    toml = (PICK / "cell.toml").read_text()
    assert "clearance_mm = 5" in toml
    (d / "cell.toml").write_text(toml.replace("clearance_mm = 5", "clearance_mm = 20"))
    return d


def test_emit_writes_the_verified_program_and_the_report(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["PICKPLACE.mod", "report.json"]
    assert (out / "PICKPLACE.mod").read_bytes() == (GOLDEN / "PICKPLACE.mod").read_bytes()
    rep = json.loads((out / "report.json").read_text())
    assert rep["ok"] is True and rep["program"] == "PICKPLACE"
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary files left
    # run again: its own files are replaced without --overwrite
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay"]) == 0
    assert "wrote" in capsys.readouterr().out


def test_emit_inform_with_report_elsewhere(tmp_path):
    out, rep = tmp_path / "prog", tmp_path / "rep"
    assert main(["emit", str(ROOT / "examples" / "obstacle_path"), "--out", str(out), "--report", str(rep),
                 "--no-replay"]) == 0
    assert [p.name for p in out.iterdir()] == ["OBSTPATH.JBI"]
    assert (out / "OBSTPATH.JBI").read_bytes() == (GOLDEN / "OBSTPATH.JBI").read_bytes()
    assert (rep / "report.json").is_file()
    # its own job is recognised (the ///COMM line comes after the positions) and replaced
    assert main(["emit", str(ROOT / "examples" / "obstacle_path"), "--out", str(out), "--report", str(rep),
                 "--no-replay"]) == 0


def test_failed_verification_exits_1_with_report_and_no_program(tmp_path, failing_cell, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(failing_cell), "--out", str(out), "--no-replay"]) == 1
    assert [p.name for p in out.iterdir()] == ["report.json"]
    assert json.loads((out / "report.json").read_text())["ok"] is False
    assert "no program written" in capsys.readouterr().err


def test_json_output(tmp_path, failing_cell, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d == {"ok": True, "language": "rapid", "files": [str(out / "PICKPLACE.mod")],
                 "report": str(out / "report.json")}
    assert main(["emit", str(failing_cell), "--out", str(out), "--no-replay", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["files"] == []


def test_failed_verification_removes_only_olpsims_own_older_program(tmp_path, failing_cell):
    out = tmp_path / "out"
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay"]) == 0
    assert main(["emit", str(failing_cell), "--out", str(out), "--no-replay"]) == 1
    assert not (out / "PICKPLACE.mod").exists()  # an older program must not pass for the current one
    mine = b"MODULE PICKPLACE\r\n  ! my own\r\nENDMODULE\r\n"
    (out / "PICKPLACE.mod").write_bytes(mine)
    assert main(["emit", str(failing_cell), "--out", str(out), "--no-replay", "--overwrite"]) == 1
    assert (out / "PICKPLACE.mod").read_bytes() == mine


def test_lang_must_match_the_controller(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(PICK), "--lang", "inform", "--out", str(out), "--no-replay"]) == 2
    assert "speaks rapid, not inform" in capsys.readouterr().err
    assert not out.exists()
    assert main(["emit", str(PICK), "--lang", "rapid", "--out", str(out), "--no-replay"]) == 0
    obst = str(ROOT / "examples" / "obstacle_path")
    assert main(["emit", obst, "--robot", "motoman_gp7", "--lang", "rapid", "--out", str(tmp_path / "o2")]) == 2
    assert "motoman_gp7 (YRC1000) speaks inform, not rapid" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:  # a language olpsim has no post-processor for: a usage error
        main(["emit", str(PICK), "--lang", "val3", "--out", str(out)])
    assert e.value.code == 2
    assert main(["emit", str(PICK), "--lang", "urscript", "--out", str(out), "--no-replay"]) == 2
    assert "speaks rapid, not urscript" in capsys.readouterr().err


def test_a_robot_without_a_post_processor_is_a_usage_error(tmp_path, capsys, monkeypatch):
    from olpsim.codegen import registry

    monkeypatch.delitem(registry.BUILTIN, "urscript")  # and an install's entry point of it (CI installs olpsim)
    monkeypatch.setattr(registry, "_installed", lambda: {})
    assert main(["emit", str(PICK), "--robot", "ur5", "--out", str(tmp_path / "o"), "--no-replay"]) == 2
    assert "no post-processor for 'urscript'" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_a_file_olpsim_did_not_write_is_kept(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    theirs = b"MODULE PICKPLACE\r\nENDMODULE\r\n"
    (out / "PICKPLACE.mod").write_bytes(theirs)
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay"]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (out / "PICKPLACE.mod").read_bytes() == theirs and not (out / "report.json").exists()
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay", "--overwrite"]) == 0
    assert (out / "PICKPLACE.mod").read_bytes() == (GOLDEN / "PICKPLACE.mod").read_bytes()


def test_a_foreign_report_json_is_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.json").write_text('{"mine": true}')
    assert main(["emit", str(PICK), "--out", str(out), "--no-replay"]) == 2
    assert json.loads((out / "report.json").read_text()) == {"mine": True}


def test_no_cell_uses_the_bundled_example_and_says_so(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["emit", "--no-replay"]) == 0
    assert "bundled example pick_place" in capsys.readouterr().err
    assert (tmp_path / "out" / "PICKPLACE.mod").is_file()


def test_dialect_override_from_cell_toml(tmp_path):
    """[program] dialect overrides robot.toml: an MH5 on an NX100 gets a 6-field RCONF and 2-decimal angles."""
    import shutil

    from olpsim.codegen.inform.jbi import check_jbi
    from olpsim.errors import InputError
    from olpsim.scene.config import config_from_dict

    src = Path(__file__).resolve().parents[1] / "examples" / "obstacle_path"
    cell = tmp_path / "cell"
    shutil.copytree(src, cell)
    toml = (cell / "cell.toml").read_text().replace('[program]\n', '[program]\ndialect = "NX100"\n', 1)
    (cell / "cell.toml").write_text(toml)
    out = tmp_path / "out"
    assert main(["emit", str(cell), "--out", str(out), "--no-replay"]) == 0
    text = (out / "OBSTPATH.JBI").read_bytes().decode("ascii")
    rconf = [ln for ln in text.split("\r\n") if ln.startswith("///RCONF ")]
    assert rconf and all(len(ln.split(" ", 1)[1].split(",")) == 6 for ln in rconf)
    c0 = [ln for ln in text.split("\r\n") if ln.startswith("C00001=")][0]
    assert all(len(v.split(".")[1]) == 2 for v in c0.split("=")[1].split(",")[3:])
    check_jbi(text, dialect="NX100")
    from olpsim.codegen import post_for

    # checked by the posts of the cell's languages (check_cell), when the pipeline reads the cell
    with pytest.raises(InputError, match="program.dialect: a rapid controller has no dialect"):
        post_for("rapid").check_cell(config_from_dict({"robot": "abb_irb120", "program": {"dialect": "NX100"}}))
    with pytest.raises(InputError, match="program.dialect: 'NX999' is not a known Motoman controller; known: NX100"):
        post_for("inform").check_cell(config_from_dict({"robot": "motoman_mh5", "program": {"dialect": "NX999"}}))


def test_emit_report_dir_gets_html_and_ordinary_permissions(tmp_path):
    import os
    import stat

    root = Path(__file__).resolve().parents[1]
    code = main(["emit", str(root / "examples" / "faults" / "wall_linear"), "--out", str(tmp_path / "out"),
                 "--report", str(tmp_path / "rep"), "--no-replay"])
    assert code == 1 and not (tmp_path / "out").exists()  # failed: no program, not even its folder
    html = (tmp_path / "rep" / "report.html").read_text()
    assert "<svg" in html and "FAIL" in html
    mask = os.umask(0)
    os.umask(mask)
    for p in (tmp_path / "rep").iterdir():
        assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~mask, p
