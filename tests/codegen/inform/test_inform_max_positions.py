"""cell.toml [program] max_positions: an INFORM job holding more C positions is refused (exit 2, no file)."""

import re
import shutil

import pytest

from olpsim.cli import main
from olpsim.scene import examples_dir


def _cell(tmp_path, limit):
    d = tmp_path / f"cell_{limit}"
    shutil.copytree(examples_dir() / "obstacle_path", d)
    text = (d / "cell.toml").read_text()
    assert "[program]\n" in text and "max_positions" not in text
    (d / "cell.toml").write_text(text.replace("[program]\n", f"[program]\nmax_positions = {limit}\n", 1))
    return d


@pytest.fixture(scope="module")
def n_positions(tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    assert main(["emit", str(examples_dir() / "obstacle_path"), "--out", str(out), "--no-replay"]) == 0
    jbi = (out / "OBSTPATH.JBI").read_bytes().decode("ascii")
    n = len(re.findall(r"^C\d{5}=", jbi, flags=re.M))
    assert f"///NPOS {n}," in jbi and n > 100
    return n


def test_exactly_the_limit_is_written(tmp_path, n_positions, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(_cell(tmp_path, n_positions)), "--out", str(out), "--no-replay"]) == 0
    assert (out / "OBSTPATH.JBI").is_file()


def test_one_over_the_limit_is_refused_with_no_file(tmp_path, n_positions, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(_cell(tmp_path, n_positions - 1)), "--out", str(out), "--no-replay"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"more than {n_positions - 1} positions in one job" in err[0]
    assert "max_positions" in err[0]
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.parametrize("bad", ["0", "100001", "1.5"])
def test_out_of_range(tmp_path, bad, capsys):
    assert main(["inspect", str(_cell(tmp_path, bad))]) == 2
    assert "program.max_positions" in capsys.readouterr().err
