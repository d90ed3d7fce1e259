"""The workbench in FreeCAD's GUI, once, under xvfb-run (Debian's freecad-python3 and xvfb; .ci/run
installs them): it activates, Verify runs from a macro (the findings listed, their objects
coloured, the TCP path drawn), Show motion moves the links, and the 3D view is not blank."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
FREECAD = shutil.which("freecad") or shutil.which("FreeCAD")
XVFB_RUN = shutil.which("xvfb-run")


@pytest.fixture(scope="module")
def gui(tmp_path_factory):
    if FREECAD is None or XVFB_RUN is None:
        pytest.fail("freecad or xvfb-run not found: apt-get install freecad-python3 xvfb (.ci/run does)")
    home = tmp_path_factory.mktemp("home")
    env = {**os.environ, "HOME": str(home), "PYTHONPATH": str(ROOT)}
    env.pop("XDG_DATA_HOME", None)
    subprocess.run([sys.executable, "-m", "olpsim", "freecad", "install"], env=env, check=True, capture_output=True,
                   timeout=60)
    run = tmp_path_factory.mktemp("gui")
    out = run / "result.json"
    fc_env = {"HOME": str(home), "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "OLPSIM_SCENARIO_OUT": str(out),
              "OLPSIM_TESTS_FREECAD": str(ROOT / "tests" / "freecad"), "OLPSIM_ROBOTS": os.environ["OLPSIM_ROBOTS"],
              # FreeCAD's start page is a QtWebEngine view, whose sandbox refuses to run as root (CI)
              "QTWEBENGINE_DISABLE_SANDBOX": "1"}
    r = subprocess.run([XVFB_RUN, "-a", "-s", "-screen 0 1280x1024x24", FREECAD,
                        str(ROOT / "tests" / "freecad" / "gui_scenario.py")], cwd=run, env=fc_env,
                       capture_output=True, text=True, timeout=600)
    assert out.is_file(), f"no result (exit {r.returncode}): {r.stdout[-2000:]} {r.stderr[-2000:]}"
    d = json.loads(out.read_text())
    assert d.get("done"), d.get("error")
    return d


def test_the_workbench_activates_with_its_commands(gui):
    assert gui["workbench"] == "OlpsimWorkbench"
    assert gui["commands"] == sorted(["olpsim_Tag", "olpsim_Settings", "olpsim_Verify", "olpsim_ShowMotion",
                                      "olpsim_Emit", "olpsim_Repair", "olpsim_Calibrate"])


def test_verify_from_a_macro_lists_and_colours_the_findings(gui):
    assert gui["ok"] is False and gui["findings"] == ["collision"] and gui["panel"] is True
    assert "Box" in gui["coloured"] and gui["wall_colour"][0] == 1.0 and gui["wall_colour"][1] < 0.5
    assert gui["tcp_path_length_mm"] > 300


def test_show_motion_moves_the_links(gui):
    assert gui["frames"] > 10 and gui["links"] >= 6 and gui["links_moved"] >= 4


def test_the_settings_panel_and_tag_from_a_macro(gui):
    assert gui["speed_setting"] == "150"
    assert json.loads(gui["operations_setting"]) == {"C": {"kind": "io", "do": 7, "value": True, "wait_s": 0.2}}
    assert gui["tagged"] == ["risk_clamp zone"] and gui["tagged_label"] == "risk_clamp zone"


def test_calibrate_moves_the_frame_by_the_fit(gui):
    assert gui["calibrate_rms_mm"] < 1e-6
    assert gui["frame_after"] == pytest.approx([302.0, -300.0, 0.0], abs=1e-6)


def test_the_3d_view_is_not_blank(gui):
    img = Image.open(gui["screenshot"]).convert("RGB")
    assert img.size == (800, 600)
    colours = img.getcolors(maxcolors=1 << 20)
    white = sum(n for n, c in colours if c == (255, 255, 255))
    assert len(colours) > 50 and white < 0.95 * 800 * 600
    reds = sum(n for n, (r, g, b) in colours if r > 150 and g < 80 and b < 80)
    assert reds > 500  # the wall of the finding, coloured
