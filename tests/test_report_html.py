"""report.html (issue 8): contents, determinism, and the page rendered in headless Chromium."""

import os
import re
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest
from _browser import chromium

from olpsim.cli import main
from olpsim.pipeline import check
from olpsim.report.html import render_html, write_report_dir
from olpsim.report.svg import decimate
from olpsim.scene import load_cell

ROOT = Path(__file__).resolve().parents[1]


def _need_pillow():
    """Pillow writes and reads the images; a missing dependency must not pass silently in CI."""
    try:
        import PIL  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            pytest.fail("Pillow is not installed: olpsim preview needs it (pillow in pyproject's dependencies)")
        pytest.skip("Pillow is not installed (pip install pillow)")
WALL = ROOT / "examples" / "faults" / "wall_linear"
MAGENTA = (255, 0, 255)

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--hide-scrollbars"]


@pytest.fixture(scope="module")
def report():
    return check(load_cell(WALL / "cell.step"), replay=False)


def _png(colour, size=(64, 48)) -> bytes:
    """A solid PNG, written by hand (no Pillow needed)."""
    w, h = size
    raw = b"".join(b"\x00" + bytes(colour) * w for _ in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


#: The classic 1x1 GIF.
GIF = bytes.fromhex("47494638396101000100800000000000ffffff21f90401000000002c00000000010001000002024401003b")


def test_report_carries_a_clearance_profile_that_sees_the_collision(report):
    p = report.clearance
    assert p is not None and len(p.distance) == report.samples
    assert report.minimum_clearance_mm == pytest.approx(p.minimum * 1000)
    assert p.minimum < 0  # the tool is inside the wall
    i = p.argmin
    assert set(p.bodies[i]) == {"tool", "obstacle/wall"}
    assert np.all(p.distance <= p.cap + 1e-12)
    f = next(f for f in report.findings if f.kind == "collision")
    assert p.distance[np.searchsorted(p.t, f.t_s)] <= p.threshold + 1e-6  # below the threshold when found


def test_a_passing_cell_keeps_its_clearance_and_shows_its_grasp_windows():
    """pick_place passes: its smallest clearance is at least the threshold, but for the
    grasp and release windows, where the tool may touch its part (left out, shaded)."""
    r = check(load_cell(ROOT / "examples" / "pick_place" / "cell.step"), replay=False)
    p = r.clearance
    assert r.ok and p.minimum >= p.threshold - 1e-9 and 0 < p.minimum < p.cap
    assert len(p.windows) == 6  # three grasps, three releases
    html = render_html(r)
    assert html.count('class="window"') == 6 and 'id="status">PASS<' in html


def test_page_has_summary_findings_moves_and_plots(report):
    html = render_html(report)
    assert html.startswith("<!DOCTYPE html>")
    assert 'id="status">FAIL<' in html and "abb_irb120" in html and f"{report.cycle_time_s:.2f} s" in html
    findings = re.search(r'<table id="findings">(.*?)</table>', html, re.S).group(1)
    assert findings.count('<tr class="finding">') == len(report.findings) == 1
    assert "tool collides with wall" in html
    moves = re.search(r'<table id="moves">(.*?)</table>', html, re.S).group(1)
    assert moves.count("<tr") == len(report.moves) + 1  # header
    assert moves.count('<tr class="finding">') == 1  # the move with the collision
    assert html.count('<svg xmlns="http://www.w3.org/2000/svg" class="plot"') == 6 + 1  # joints + clearance
    assert html.count('class="threshold"') == 1 and html.count("<polyline") == 7
    assert html.count('class="finding"') >= 2  # the collision marked on the clearance plot (and the table)
    # self-contained: no scripts, no external references
    assert "<script" not in html.lower()
    assert not re.search(r'(src|href)="(?!data:)', html)
    assert "http" not in html.replace('xmlns="http://www.w3.org/2000/svg"', "")


def test_page_is_deterministic_and_dates_only_from_source_date_epoch(report, monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    a, b = render_html(report), render_html(report)
    assert a == b and "date</td>" not in a
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    c = render_html(report)
    assert "2023-11-14 22:13 UTC" in c and c == render_html(report)


def test_keyframes_and_animation_are_inlined(report, tmp_path):
    gif = tmp_path / "a.gif"
    gif.write_bytes(GIF)
    html = render_html(report, [("key 1", _png(MAGENTA), False), ("finding", _png((255, 0, 0)), True)], gif)
    assert html.count('src="data:image/png;base64,') == 2
    assert html.count('src="data:image/gif;base64,') == 1
    assert '<figure class="alert">' in html
    with pytest.raises(ValueError):
        render_html(report, [("not an image", b"hello")])


def test_decimate_keeps_the_extremes():
    x = np.linspace(0, 1, 100_000)
    y = np.sin(40 * x)
    y[54321] = -7.0
    dx, dy = decimate(x, y, 300)
    assert len(dx) <= 602 and dy.min() == -7.0 and dy.max() == y.max() and dx[0] == 0 and dx[-1] == 1


def test_verify_report_flag_writes_json_and_html(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["verify", str(WALL), "--no-replay", "--report", str(out)]) == 1
    assert (out / "report.json").is_file()
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "FAIL" in html and "<svg" in html
    assert "report.html" in capsys.readouterr().err


@pytest.mark.parametrize("step", ["cells/freecad_fault_wall.step", "wall_cell/cell.step"])
def test_the_report_is_titled_with_the_cell_name(tmp_path, step):
    """A STEP file named for its cell gives the title its stem, not its folder's name (issue 29 item 9);
    a CELL folder's ``cell.step`` gives the folder's name."""
    import shutil

    src = tmp_path / step
    src.parent.mkdir()
    shutil.copy(WALL / "cell.step", src)
    shutil.copy(WALL / "cell.toml", src.with_name("cell.toml"))
    out = tmp_path / "rep"
    assert main(["verify", str(src), "--no-replay", "--report", str(out)]) == 1
    html = (out / "report.html").read_text(encoding="utf-8")
    name = "freecad_fault_wall" if src.stem != "cell" else "wall_cell"
    assert f"<title>olpsim report: {name} - FAIL</title>" in html
    assert re.search(rf"<h1>{name} <span", html)


def _run_chromium(exe, tmp_path, *args):
    profile = tmp_path / f"profile{len(list(tmp_path.glob('profile*')))}"
    cmd = [exe, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args]
    return subprocess.run(cmd, capture_output=True, timeout=120)


def test_page_renders_in_headless_chromium_with_its_images(report, tmp_path):
    exe = chromium()
    paths = write_report_dir(tmp_path / "rep", report, [("keyframe", _png(MAGENTA, (320, 240)), False)])
    url = paths["html"].resolve().as_uri()

    dom = _run_chromium(exe, tmp_path, "--dump-dom", url)
    assert dom.returncode == 0, dom.stderr.decode(errors="replace")[-2000:]
    text = dom.stdout.decode("utf-8")
    assert 'id="status">FAIL<' in text
    assert len(re.findall(r'<img [^>]*src="data:image/png;base64,', text)) == 1
    assert len(re.findall(r"<svg ", text)) == 7 and len(re.findall(r"<polyline ", text)) == 7

    _need_pillow()  # to read the screenshot
    from PIL import Image

    shot = tmp_path / "shot.png"
    res = _run_chromium(exe, tmp_path, "--window-size=1100,1400", f"--screenshot={shot}", url)
    assert res.returncode == 0 and shot.is_file(), res.stderr.decode(errors="replace")[-2000:]
    im = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert im.shape[:2] == (1400, 1100)
    # the inlined keyframe was decoded and drawn: a block of pure magenta of about its size
    mag = np.all(np.abs(im - MAGENTA) <= 2, axis=2)
    assert mag.sum() > 0.7 * 320 * 240, mag.sum()  # shown at 320 px wide
    # the FAIL badge (#d62728) and the plots' lines (#1f77b4, anti-aliased) are on the page
    assert np.all(np.abs(im - (0xD6, 0x27, 0x28)) <= 8, axis=2).sum() > 200
    assert np.all(np.abs(im - (0x1F, 0x77, 0xB4)) <= 40, axis=2).sum() > 200
    assert len(np.unique(im.reshape(-1, 3), axis=0)) > 50  # not a blank or error page
