"""Issue 10: the STEP read runs in its child while the parent imports the later stages; the parent
never loads OCP; a product repeated at every target is tessellated once and placed per instance."""

import os
import subprocess
import sys
import time

import numpy as np
import pytest

from olpsim.errors import InputError
from olpsim.scene import examples_dir, load_cell
from olpsim.scene.contain import start

PICK = examples_dir() / "pick_place" / "cell.step"


def test_parent_imports_nothing_of_ocp(tmp_path):
    code = ("import sys\nfrom olpsim.cli import main\n"
            f"rc = main(['emit', {str(PICK.parent)!r}, '--out', {str(tmp_path / 'out')!r}, '--no-replay'])\n"
            "assert rc == 0, rc\nassert not [m for m in sys.modules if m == 'OCP' or m.startswith('OCP.')], 'OCP'\n"
            "assert 'pinocchio' in sys.modules and 'trimesh' in sys.modules\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "out" / "PICKPLACE.mod").is_file()


def test_meanwhile_runs_while_the_child_reads():
    seen = []
    cell = load_cell(PICK, meanwhile=lambda: seen.append(time.monotonic()))
    assert len(seen) == 1 and len(cell.steps) > 0


def test_an_error_in_meanwhile_stops_the_child_and_propagates():
    def slow():
        time.sleep(30)
        return "late"

    t = time.monotonic()
    pending = start("x.step", slow)
    pid = pending._pid
    pending.cancel()
    assert time.monotonic() - t < 10
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)  # reaped: no zombie left behind

    with pytest.raises(KeyError, match="boom"):
        load_cell(PICK, meanwhile=lambda: (_ for _ in ()).throw(KeyError("boom")))


def test_result_of_a_pending_read_comes_back_once():
    p = start("x.step", lambda: 41 + 1)
    assert p.result() == 42
    with pytest.raises(InputError, match="could not read y.step: ZeroDivisionError"):
        start("y.step", lambda: 1 / 0).result()


def test_a_repeated_tool_model_is_the_same_mesh_placed_per_instance():
    """Every step_* of pick_place uses one tool product: each instance's mesh is that product's mesh in
    its own frame, moved by its placement (cross-checked against OCCT tessellating the moved shape)."""
    from olpsim.scene import _occ as o
    from olpsim.scene.occ_geometry import tessellate
    from olpsim.scene.step_reader import read_step

    sf = read_step(PICK)
    steps = [n for n in sf.walk() if n.raw_name.startswith("step_") and n.mesh.n_triangles]
    products = {n.product for n in steps}
    assert len(steps) >= 6 and len(products) == 1
    first = steps[0]
    local = (first.mesh.vertices - first.T_U_N[:3, 3]) @ first.T_U_N[:3, :3]  # back into the product frame
    for n in steps[1:]:
        assert np.array_equal(n.mesh.faces, first.mesh.faces)
        np.testing.assert_allclose(n.mesh.vertices, local @ n.T_U_N[:3, :3].T + n.T_U_N[:3, 3], atol=1e-12)
    # independent: OCCT's own tessellation of one moved instance has the same extent (within the deviation)
    doc = o.new_document()
    o.XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 1.0)
    r = o.STEPCAFControl_Reader()
    r.SetNameMode(True)
    r.ReadFile(str(PICK))
    r.Transfer(doc)
    tool = o.XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    labels = o.LabelSequence()
    tool.GetShapes(labels)
    for i in range(1, labels.Length() + 1):
        lab = labels.Value(i)
        if o.label_name(lab) == first.product and not o.XCAFDoc_ShapeTool.IsAssembly_s(lab):
            break
    from OCP.gp import gp_Trsf
    from OCP.TopLoc import TopLoc_Location

    T = steps[-1].T_U_N
    trsf = gp_Trsf()
    trsf.SetValues(*[float(T[i, j]) for i in range(3) for j in range(4)])
    moved = tessellate(o.XCAFDoc_ShapeTool.GetShape_s(lab).Moved(TopLoc_Location(trsf)), 0.5e-3, 0.35)
    np.testing.assert_allclose(moved.bounds(), steps[-1].mesh.bounds(), atol=1e-3)


@pytest.mark.parametrize("name", ["nan_placement", "dangling_reference", "truncated_step", "binary_junk",
                                  "non_orthonormal_placement", "degenerate_arc_radius_0"])
@pytest.mark.parametrize("fork", [True, False])
def test_the_text_checks_say_the_same_in_parent_or_child(name, fork, tmp_path, capsys, monkeypatch):
    """Forked, the parent checks the file as text while the child reads it with OCCT; without fork
    (OLPSIM_NO_FORK=1) the reader checks first, in-process. The same file gets the same one line."""
    from test_bad_input_corpus import CORPUS, test_bad_input

    if fork:
        monkeypatch.delenv("OLPSIM_NO_FORK", raising=False)
    else:
        monkeypatch.setenv("OLPSIM_NO_FORK", "1")
    case = next(c for c in CORPUS if c.name == name)
    test_bad_input(case, tmp_path, capsys, monkeypatch)


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="Linux /proc needed to count threads")
def test_the_command_keeps_blas_single_threaded_unless_told():
    """An OpenBLAS thread pool makes glibc's malloc take its locked path, also in the reader's child
    (OCCT's transfer ran 14 % slower): the `olpsim` command asks for one BLAS thread before numpy
    loads, unless the user set a thread count; main() used as a library leaves the environment alone."""
    # the command's run without its end (console() ends the process: olpsim/cli/_exit.py)
    code = ("import os, sys\nsys.argv = ['olpsim', 'fk', 'abb_irb120', '0', '0', '0', '0', '30', '0']\n"
            "from olpsim.cli import run_command\nrun_command()\n"
            "import numpy\nprint(len(os.listdir('/proc/self/task')), os.environ.get('OPENBLAS_NUM_THREADS'))\n")
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS",
                                                             "OMP_NUM_THREADS")}

    def run(code, **extra):
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                           env=dict(env, **extra))
        assert p.returncode == 0, p.stderr
        return p.stdout.split()[-2:]

    assert run(code) == ["1", "1"]
    assert run(code, OPENBLAS_NUM_THREADS="2")[1] == "2"  # the user's choice stands
    assert run(code, OMP_NUM_THREADS="2")[1] == "None"  # so does a thread count given another way
    lib = ("import os\nfrom olpsim.cli import main\nmain(['fk', 'abb_irb120', '0', '0', '0', '0', '30', '0'])\n"
           "print(0, os.environ.get('OPENBLAS_NUM_THREADS'))\n")
    assert run(lib)[1] == "None"  # a library caller's environment is not touched


def test_a_placement_without_arguments_is_bad_input_not_an_internal_error(tmp_path, capsys):
    """Found by review: the parent-side text check tripped (ValueError) on `AXIS2_PLACEMENT_3D;`."""
    import re
    import shutil

    from olpsim.cli import main

    d = tmp_path / "cell"
    shutil.copytree(PICK.parent, d)
    text = (d / "cell.step").read_text()
    text, n = re.subn(r"(#\d+) = AXIS2_PLACEMENT_3D\([^;]*\);", r"\1 = AXIS2_PLACEMENT_3D;", text, count=1)
    assert n == 1
    (d / "cell.step").write_text(text)
    assert main(["inspect", str(d)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("olpsim: error: ")  # exit 2, one line (OCCT reads on)


def test_any_error_of_the_parent_side_check_is_about_the_file(monkeypatch):
    import olpsim.scene.step_check as sc

    def boom(path):
        raise IndexError("list index out of range")

    monkeypatch.setattr(sc, "check_step_text", boom)
    with pytest.raises(InputError, match=r"could not read .*cell\.step: IndexError: list index out of range"):
        load_cell(PICK)


def test_ctrl_c_while_waiting_stops_the_child_at_once():
    import signal

    pending = start("x.step", time.sleep, 30)
    pid = pending._pid
    old = signal.signal(signal.SIGALRM, lambda *a: (_ for _ in ()).throw(KeyboardInterrupt()))
    signal.setitimer(signal.ITIMER_REAL, 0.3)
    t = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            pending.result()
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    assert time.monotonic() - t < 5
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)  # killed and reaped


def test_cancelled_or_dropped_reads_leave_nothing_behind():
    import gc

    p = start("x.step", time.sleep, 30)
    p.cancel()
    with pytest.raises(RuntimeError, match="cancelled"):
        p.result()
    q = start("x.step", time.sleep, 30)
    pid, fd = q._pid, q._fd
    del q
    gc.collect()
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)
    with pytest.raises(OSError):
        os.fstat(fd)  # the pipe is closed


def test_a_host_that_ignores_sigchld_still_gets_the_right_outcomes():
    code = ("import signal, time\nsignal.signal(signal.SIGCHLD, signal.SIG_IGN)\n"
            "from olpsim.scene.contain import start\nfrom olpsim.scene import load_cell, examples_dir\n"
            "assert start('x', lambda: 42).result() == 42\n"
            "try:\n    load_cell(examples_dir() / 'pick_place', meanwhile=lambda: 1 / 0)\n"
            "except ZeroDivisionError:\n    print('ok')\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr


def test_a_reader_that_never_finishes_is_stopped(monkeypatch):
    """Defence in depth behind the text checks: a file that makes OCCT loop (the mutation run found
    one, 1.E+400 in a 2D point) ends as bad input after OLPSIM_READ_TIMEOUT_S, the child killed."""
    monkeypatch.setenv("OLPSIM_READ_TIMEOUT_S", "0.5")
    p = start("x.step", time.sleep, 30)
    pid = p._pid
    t = time.monotonic()
    with pytest.raises(InputError, match=r"could not read x.step: the CAD kernel did not finish within 0.5 s"):
        p.result()
    assert time.monotonic() - t < 5
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)
    monkeypatch.setenv("OLPSIM_READ_TIMEOUT_S", "soon")
    with pytest.raises(InputError, match="OLPSIM_READ_TIMEOUT_S='soon'"):
        start("x.step", lambda: 1).result()


def test_the_looping_mutant_is_refused_by_the_text_check(tmp_path, capsys):
    import shutil

    from olpsim.cli import main

    d = tmp_path / "cell"
    shutil.copytree(examples_dir() / "faults" / "unreachable", d)
    text = (d / "cell.step").read_text()
    assert text.count("CARTESIAN_POINT('',(0.,60.));") == 1
    (d / "cell.step").write_text(text.replace("CARTESIAN_POINT('',(0.,60.));", "CARTESIAN_POINT('',(1.E+400,60.));"))
    assert main(["inspect", str(d)]) == 2
    err = capsys.readouterr().err
    assert "holds the number 1.E+400, beyond any coordinate" in err and len(err.strip().splitlines()) == 1


def test_a_huge_finite_coordinate_is_refused_too(tmp_path, capsys):
    """1.E+300 is a double, but its square is not: found by the mutation run (seed 1), where it leaked a
    numpy overflow warning onto stderr before a one-line error with a 300-digit coordinate."""
    import re
    import shutil

    from olpsim.cli import main

    d = tmp_path / "cell"
    shutil.copytree(examples_dir() / "obstacle_path", d)
    text = (d / "cell.step").read_text()
    text, n = re.subn(r"CARTESIAN_POINT\('',\(320\.,", "CARTESIAN_POINT('',(-1.E+300,", text, count=1)
    assert n == 1
    (d / "cell.step").write_text(text)
    assert main(["inspect", str(d)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "holds the number -1.E+300, beyond any coordinate" in err[0]


@pytest.mark.parametrize("debug", ["", "1"])
def test_the_command_prints_no_numpy_warnings_unless_debugging(debug):
    code = ("import numpy as np\nfrom olpsim.cli import quiet_numeric_warnings\nquiet_numeric_warnings()\n"
            "x = np.float64(1e300) * np.float64(1e300)\nprint(x)\n")
    env = dict(os.environ, OLPSIM_DEBUG=debug)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
    assert p.returncode == 0 and p.stdout.strip() == "inf"
    assert ("RuntimeWarning" in p.stderr) == bool(debug), p.stderr
