"""``olpsim serve`` driven through a real subprocess: JSON lines in, JSON lines out (docs/serve.md)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from olpsim.cli.serve_cmd import BadRequest, argv_of

ROOT = Path(__file__).resolve().parents[1]
WALL = str(ROOT / "examples" / "faults" / "wall_linear")


@pytest.fixture(scope="module")
def answers(tmp_path_factory):
    """One worker, one session: every request's answer, by id."""
    tmp = tmp_path_factory.mktemp("serve")
    bad_toml = tmp / "bad"
    bad_toml.mkdir()
    (bad_toml / "cell.step").write_bytes((ROOT / "examples" / "pick_place" / "cell.step").read_bytes())
    (bad_toml / "cell.toml").write_text("[motion]\nlinear_speed_mm_s = -5\n", encoding="utf-8")
    requests = [
        {"id": "hello", "op": "hello"},
        {"id": "verify", "op": "verify", "cell": WALL, "replay": False},
        {"id": "missing", "op": "verify", "cell": str(tmp / "nope.step")},
        {"id": "toml", "op": "inspect", "cell": str(bad_toml)},
        {"id": "unknown_op", "op": "frobnicate"},
        {"id": "unknown_field", "op": "verify", "cell": WALL, "speed": 3},
        {"id": "wrong_type", "op": "verify", "cell": WALL, "replay": "no"},
        "not json",
        {"id": "inspect", "op": "inspect", "cell": WALL},
        {"id": "emit_fail", "op": "emit", "cell": WALL, "out": str(tmp / "out"), "replay": False},
        {"id": "emit", "op": "emit", "cell": str(ROOT / "examples" / "pick_place"), "out": str(tmp / "pp"),
         "replay": False},
        {"id": "motion", "op": "motion", "cell": str(ROOT / "examples" / "pick_place"), "out": str(tmp / "motion"),
         "replay": False},
        {"id": "bye", "op": "bye"},
    ]
    text = "".join((r if isinstance(r, str) else json.dumps(r)) + "\n" for r in requests)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    r = subprocess.run([sys.executable, "-m", "olpsim", "serve"], input=text, capture_output=True, text=True,
                       env=env, cwd=tmp, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == len(requests), r.stdout  # one answer per request, nothing else on stdout
    got = [json.loads(s) for s in lines]
    assert "Traceback" not in r.stderr
    by_id = {("bad_json" if a["id"] is None else a["id"]): a for a in got}
    by_id["emit_report"] = json.loads((tmp / "pp" / "report.json").read_text())
    by_id["emit_report"].pop("emitted")
    return by_id | {"_tmp": tmp}


def test_hello_says_the_worker_is_warm(answers):
    a = answers["hello"]
    assert a["status"] == 0 and a["result"]["ok"] and a["result"]["warm"] is True
    assert set(a["result"]["ops"]) >= {"inspect", "verify", "emit", "repair", "calibrate"}


def test_verify_answers_what_verify_json_prints(answers):
    cli = subprocess.run([sys.executable, "-m", "olpsim", "verify", WALL, "--json", "--no-replay"],
                         capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=300)
    a = answers["verify"]
    assert a["status"] == cli.returncode == 1
    assert a["result"] == json.loads(cli.stdout)
    assert a["result"]["findings"][0]["kind"] == "collision"


def test_a_missing_file_is_a_structured_error(answers):
    a = answers["missing"]
    assert a["status"] == 2
    err = a["result"]["error"]
    assert a["result"]["ok"] is False and err["code"] == "bad_input"
    assert err["file"].endswith("nope.step") and "nope.step" in err["message"] and err["line"] is None


def test_a_bad_cell_toml_names_the_file_and_key(answers):
    err = answers["toml"]["result"]["error"]
    assert answers["toml"]["status"] == 2
    assert err["file"].endswith("cell.toml") and "linear_speed_mm_s" in err["message"]


@pytest.mark.parametrize("rid, words", [("unknown_op", "frobnicate"), ("unknown_field", "'speed'"),
                                        ("wrong_type", "true or false"), ("bad_json", "not a JSON object")])
def test_bad_requests_are_answered_not_fatal(answers, rid, words):
    a = answers[rid]
    assert a["status"] == 2 and a["result"]["error"]["code"] == "bad_request"
    assert words in a["result"]["error"]["message"]


def test_the_worker_goes_on_after_errors(answers):
    assert answers["inspect"]["status"] == 0
    assert [s["name"] for s in answers["inspect"]["result"]["steps"]] == ["step_1", "step_2"]


def test_emit_writes_only_a_verified_program(answers):
    tmp = answers["_tmp"]
    assert answers["emit_fail"]["status"] == 1 and answers["emit_fail"]["result"]["files"] == []
    assert not [p for p in (tmp / "out").iterdir() if p.name != "report.json"]
    a = answers["emit"]
    assert a["status"] == 0 and a["result"]["ok"] and a["result"]["language"] == "rapid"
    assert [Path(p).name for p in a["result"]["files"]] == ["PICKPLACE.mod"]
    assert (tmp / "pp" / "PICKPLACE.mod").read_text().startswith("MODULE PICKPLACE")


def test_motion_gives_the_report_and_the_moving_bodies(answers):
    a = answers["motion"]
    assert a["status"] == 0 and a["result"]["report"] == answers["emit_report"]
    m = a["result"]["motion"]
    assert "robot/link_6" in m["bodies"] and "tool" in m["bodies"]
    assert len(m["t_s"]) == len(m["poses"]) == len(m["tcp_mm"]) > 10
    assert all(len(frame) == len(m["bodies"]) and all(len(p) == 7 for p in frame) for frame in m["poses"])
    from olpsim.report.scene3d import link_visuals
    from olpsim.robot import load_robot

    checked = link_visuals(load_robot("abb_irb120"), collision=True)
    for mesh in m["meshes"]:
        data = Path(mesh["file"]).read_bytes()  # binary STL: 80 + 4 + 50 bytes a triangle
        n = int.from_bytes(data[80:84], "little")
        assert n > 0 and len(data) == 84 + 50 * n
        if mesh["role"] == "robot":  # the link as the collision check sees it
            assert n == len(checked[mesh["name"].split("/", 1)[1]][1])
    # mm, not m: the IRB 120's TCP stays within its reach (580 mm) of the base, and moves
    assert all(sum(c * c for c in p) ** 0.5 < 800 for p in m["tcp_mm"]) and max(p[0] for p in m["tcp_mm"]) > 100


def test_bye_ends_the_session(answers):
    assert answers["bye"]["status"] == 0


def test_requests_become_the_commands_argv():
    assert argv_of({"op": "verify", "cell": "c", "replay": False, "report": "r"}) == [
        "verify", "c", "--no-replay", "--report", "r", "--json"]
    assert argv_of({"op": "repair", "cell": "c", "out": "o", "time_limit_s": 2, "seed": 3, "overwrite": True}) == [
        "repair", "c", "--out", "o", "--time-limit", "2.0", "--seed", "3", "--overwrite", "--json"]
    assert argv_of({"op": "calibrate", "cell": "c", "points": "p.csv"}) == [
        "calibrate", "frame", "c", "--points", "p.csv", "--json"]
    with pytest.raises(BadRequest, match="'out' is required"):
        argv_of({"op": "emit", "cell": "c"})
    with pytest.raises(BadRequest, match="a whole number"):
        argv_of({"op": "repair", "cell": "c", "out": "o", "seed": True})


def test_sigterm_ends_an_idle_worker_with_143():
    import signal

    p = subprocess.Popen([sys.executable, "-m", "olpsim", "serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        p.stdin.write('{"id": 1, "op": "hello"}\n')
        p.stdin.flush()
        assert json.loads(p.stdout.readline())["result"]["warm"] is True  # waiting for the next request now
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 143 and err.strip().splitlines() == ["olpsim: terminated (SIGTERM)"], err
