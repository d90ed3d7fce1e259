"""Issue 29 item 7: every command with --json prints a JSON object on every exit; on exit 2
``{"ok": false, "error": {"code", "message", "file", "line"}}``, the object ``olpsim serve`` answers."""

import argparse
import json

import pytest

from olpsim.cli import build_parser, main
from olpsim.cli.failure import failure, where

#: Per command with --json, a run that must exit 2 (a name that does not exist).
BAD = {
    "robots": ["robots", "abb_irb9000", "--json"],
    "fk": ["fk", "abb_irb9000", "0", "0", "0", "0", "0", "0", "--json"],
    "ik": ["ik", "abb_irb9000", "--pose", "300", "0", "300", "0", "0", "1", "0", "--json"],
    "inspect": ["inspect", "nope.step", "--json"],
    "plan": ["plan", "nope.step", "--json"],
    "verify": ["verify", "nope.step", "--json"],
    "emit": ["emit", "nope.step", "--json"],
    "preview": ["preview", "nope.step", "--json"],
    "regress": ["regress", "no_such_dir", "--json"],
    "calibrate frame": ["calibrate", "frame", "nope.step", "--points", "nope.csv", "--json"],
    "calibrate tool": ["calibrate", "tool", "abb_irb9000", "--joints", "nope.csv", "--json"],
    "repair": ["repair", "nope.step", "--out", "out_never", "--json"],
    "freecad install": ["freecad", "install", "--mod-dir", "/proc/version/x", "--json"],
    "place": ["place", "nope.step", "--region", "x=0..1,y=0..1", "--out", "out_never", "--json"],
    "import-cl": ["import-cl", "nope.apt", "--cell", "nope.step", "--json"],
}


def _json_commands() -> set[str]:
    """Every (sub)command whose parser has --json."""
    found = set()

    def walk(p: argparse.ArgumentParser, name: str) -> None:
        if any("--json" in a.option_strings for a in p._actions):
            found.add(name)
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for sub, sp in a.choices.items():
                    walk(sp, f"{name} {sub}".strip())

    walk(build_parser(), "")
    return found


def test_the_table_covers_every_command_with_json():
    assert _json_commands() == set(BAD)


@pytest.mark.parametrize("name", sorted(BAD))
def test_exit_2_prints_the_error_object(name, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(BAD[name])
    out, err = capsys.readouterr()
    assert code == 2, err
    d = json.loads(out)
    assert d["ok"] is False and set(d["error"]) == {"code", "message", "file", "line"}
    assert d["error"]["code"] == "bad_input"
    assert d["error"]["message"] and d["error"]["message"] in err  # the same one line as on stderr
    assert not (tmp_path / "out_never").exists()


def test_a_usage_error_with_json(capsys):
    with pytest.raises(SystemExit) as e:
        main(["verify", "--json", "--no-such-flag"])
    out, _ = capsys.readouterr()
    assert e.value.code == 2
    d = json.loads(out)
    assert d["error"]["code"] == "usage" and "--no-such-flag" in d["error"]["message"]


def test_without_json_stdout_stays_empty(capsys):
    assert main(["inspect", "nope.step"]) == 2
    assert capsys.readouterr().out == ""


def test_file_and_line_come_from_the_message(tmp_path):
    prog = tmp_path / "P.mod"
    prog.write_text("x\n")
    assert where(f"{prog}:12: MoveQ is not RAPID") == (str(prog), 12)
    assert where(f"{prog}: empty") == (str(prog), None)
    assert where("--frame X: not a frame of c.step") == (None, None)
    assert where("unknown robot 'x'; known robots: a") == (None, None)
    f = failure(ValueError("boom"))
    assert (f.status, f.code) == (3, "internal") and f.to_json()["error"]["file"] is None


def test_a_calibration_outlier_with_json(capsys, tmp_path):
    """The issue's case: calibrate frame --json on a fit with an outlier printed nothing on stdout."""
    from pathlib import Path

    cell = Path(__file__).resolve().parents[1] / "examples" / "fixture_calib"
    pts = tmp_path / "points.csv"
    pts.write_text("name,cad_x,cad_y,cad_z,robot_x,robot_y,robot_z\n"
                   "a,0,0,0,0,0,0\nb,100,0,0,100,0,0\nc,0,100,0,0,100,0\nd,0,0,100,0,0,160\n")
    code = main(["calibrate", "frame", str(cell), "--points", str(pts), "--json"])
    out, err = capsys.readouterr()
    assert code == 2
    d = json.loads(out)
    assert d["error"]["file"] == str(pts) and "RMS" in d["error"]["message"]


def test_an_internal_error_with_json(capsys, monkeypatch):
    """A bug (exit 3): the error object too, with no traceback on either stream."""
    from olpsim.cli import robots_cmd

    def broken(args):
        raise RuntimeError("a bug\nover two lines")

    monkeypatch.setattr(robots_cmd, "run", broken)
    monkeypatch.delenv("OLPSIM_DEBUG", raising=False)
    assert main(["robots", "--json"]) == 3
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert d["error"]["code"] == "internal" and d["error"]["message"].startswith("RuntimeError: a bug | over two")
    assert "Traceback" not in err and err.startswith("olpsim: internal error: RuntimeError: a bug")
