"""olpsim preview (issue 8): real off-screen MuJoCo rendering of a small cell, few small frames.

Runs the command in a child process: MuJoCo picks its OpenGL backend once, when it is
first imported, and other tests in this process import it without one.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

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


def _preview(out, *args, env=None):
    cmd = [sys.executable, "-m", "olpsim", "preview", str(WALL), "--out", str(out), "--no-replay", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)


@pytest.fixture(scope="module")
def wall(tmp_path_factory):
    _need_pillow()
    out = tmp_path_factory.mktemp("preview") / "wall"
    res = _preview(out, "--frames", "4", "--size", "320x240", "--json")
    if res.returncode == 2 and "OpenGL" in res.stderr and not os.environ.get("CI"):
        pytest.skip(f"no off-screen OpenGL here: {res.stderr.strip()}")
    return out, res


def _img(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_preview_exits_1_for_a_failing_cell_and_says_what_it_wrote(wall):
    out, res = wall
    assert res.returncode == 1, res.stderr
    doc = json.loads(res.stdout)
    assert doc["ok"] is False and doc["frames"] == 4 and doc["width"] == 320 and doc["height"] == 240
    assert doc["backend"] in ("egl", "osmesa")
    assert [f["kind"] for f in doc["findings"]] == ["collision"]
    # one keyframe per motion's end (home, step_1, step_2, home) and one for the finding
    files = [k["file"] for k in doc["keyframes"]]
    assert files == ["key_01_home.png", "key_02_step_1.png", "key_03_step_2.png", "key_04_home.png",
                     "finding_01_collision.png"]
    assert sorted(p.name for p in (out / "keyframes").iterdir()) == sorted(files)
    assert (out / "preview.json").is_file() and (out / "report.json").is_file()


def test_keyframes_show_the_cell_and_the_finding_in_red(wall):
    out, _ = wall
    home = _img(out / "keyframes" / "key_01_home.png")
    hit = _img(out / "keyframes" / "finding_01_collision.png")
    assert home.shape == hit.shape == (240, 320, 3)
    body = home[20:]  # below the label bar
    assert (body.sum(axis=2) > 60).mean() > 0.03  # the robot and the cell are in view, not a black frame

    def red(im):
        return (im[..., 0] > 90) & (im[..., 0] > 2.5 * im[..., 1]) & (im[..., 0] > 2.5 * im[..., 2])

    assert red(home).mean() < 0.001  # nothing wrong at the start
    assert red(hit).mean() > 0.08  # the banner and the frame
    scene = (slice(20, 240 - 45), slice(6, -6))  # inside the frame, above the banner
    assert red(hit[scene]).mean() > 0.004  # the wall and the tool, coloured red


def test_animation_is_a_gif_with_the_frames_and_the_report_inlines_it(wall):
    from PIL import Image

    out, _ = wall
    with Image.open(out / "preview.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == 4 and gif.size == (240, 180)
    html = (out / "report.html").read_text(encoding="utf-8")
    assert html.count('src="data:image/png;base64,') == 5 and html.count('src="data:image/gif;base64,') == 1
    assert 'data-olpsim-3d="loading"' in html  # and the 3D view of the motion (tests/test_report_3d.py)


def test_mp4_when_ffmpeg_is_installed_else_a_note(wall):
    out, res = wall
    doc = json.loads(res.stdout)
    if shutil.which("ffmpeg"):
        assert doc["mp4"] == "preview.mp4"
        head = (out / "preview.mp4").read_bytes()[:12]
        assert head[4:8] == b"ftyp"
    else:
        assert doc["mp4"] is None and not (out / "preview.mp4").exists()
        assert any(n["code"] == "preview" and "ffmpeg" in n["text"] for n in doc["notes"])


def test_no_display_backend_is_exit_2_with_what_to_install(tmp_path):
    _need_pillow()
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PYOPENGL_PLATFORM")}
    env["MUJOCO_GL"] = "glfw"
    res = _preview(tmp_path / "x", "--frames", "1", "--size", "64x48", "--no-keyframes", env=env)
    assert res.returncode == 2
    assert "libegl1" in res.stderr and "MUJOCO_GL" in res.stderr


def test_bad_size_is_exit_2(tmp_path):
    res = _preview(tmp_path / "x", "--size", "big")
    assert res.returncode == 2 and "WIDTHxHEIGHT" in res.stderr
