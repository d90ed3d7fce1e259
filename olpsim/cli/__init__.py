"""The ``olpsim`` command line: ``main(argv) -> exit status``.

Each command lives in its own module in this package and exposes
``register(subparsers)``, which adds its parser and sets ``func(args) -> int``.
Command modules import heavy libraries inside ``func`` so that start-up stays
fast. Exit status: 0 ok, 1 verification failed, 2 bad input or usage,
3 internal error (a bug: please report it).
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import OlpsimError
from ..interrupt import Terminated, received

#: Command modules, in the order ``olpsim --help`` lists them.
COMMANDS = ["robots", "fk", "inspect", "plan", "ik", "verify", "emit", "preview", "regress", "calibrate", "repair",
            "import_cl"]

EXIT_INTERNAL = 3


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors: exit 2 with one line, as argparse does
        self.print_usage(sys.stderr)
        self.exit(2, f"olpsim: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    from ..version import __version__

    p = _Parser(prog="olpsim", description="Off-line robot programming from a CAD assembly.")
    p.add_argument("--version", action="version", version=f"olpsim {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}_cmd").register(sub)
    return p


def _one_line(msg: str) -> str:
    parts = msg.splitlines()
    return msg if len(parts) <= 1 else " | ".join(p.strip() for p in parts if p.strip())


_BLAS_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


def _single_threaded_blas() -> None:
    """One OpenBLAS thread unless the user chose a thread count, set before numpy loads.

    olpsim's matrices are 3x3 and 4x4: BLAS threads never help them. But a thread pool makes the
    process multi-threaded for glibc, whose malloc then takes its slower locked path everywhere,
    also in the STEP reader's forked child: OCCT's transfer of a 10,000-target cell took 14 % longer
    with OpenBLAS's idle thread alive (bench/RESULTS.md). Only the ``olpsim`` command does this
    (:func:`console`), never :func:`main` called as a library."""
    import os

    if "numpy" not in sys.modules and not any(os.environ.get(k) for k in _BLAS_THREAD_VARS):
        os.environ["OPENBLAS_NUM_THREADS"] = "1"


def quiet_numeric_warnings() -> None:
    """The command's stderr holds one line per error: numpy's RuntimeWarnings (an overflow on a
    hostile input, say) are not printed, unless OLPSIM_DEBUG is set. Every such input still ends
    in a checked result or a one-line error of olpsim's own."""
    import os
    import warnings

    if not os.environ.get("OLPSIM_DEBUG"):
        warnings.filterwarnings("ignore", category=RuntimeWarning)


def console() -> int:
    """The ``olpsim`` command (console script and ``python -m olpsim``).

    SIGINT and SIGTERM end the run within a fraction of a second, with the STEP reader's child and
    without writing a file: exit 130 and 143 (:mod:`olpsim.interrupt`)."""
    from .. import interrupt

    interrupt.install()  # first of all: numpy's import alone takes a tenth of a second
    try:
        try:
            _single_threaded_blas()
            from .. import files

            files.keep_journal()
            quiet_numeric_warnings()
            status = main()
            if interrupt.received() is not None and status != interrupt.exit_status():
                status = _interrupted(None)  # swallowed on the way (and nothing written since): it still ends so
        except BaseException as e:  # the signal itself, or what it left behind (numpy's import made an ImportError)
            if interrupt.received() is None:
                raise
            status = _interrupted(e)
        if interrupt.received() is None:
            return status
        journal = sys.modules.get("olpsim.files")
        if journal is not None:
            journal.undo_written()  # what the run wrote before the signal: an interrupted run leaves nothing
    finally:
        interrupt.finish()
    _leave(status)
    return status


def _leave(status: int) -> None:
    """An interrupted run ends with ``status`` through the interpreter's ordinary exit (multiprocessing
    and the other libraries clean up), with SIGINT blocked from here on. A library that runs Python
    code through ``PyRun_String`` while importing (pybind11's ``exec``) leaves a KeyboardInterrupt
    raised there marked as unhandled, and Python then ends itself by sending SIGINT to itself
    (``exit_sigint``): blocked, that signal cannot end it, and the exit status is 130 as ours."""
    import signal

    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})


def _interrupted(e: BaseException | None) -> int:
    import signal

    from .. import interrupt

    interrupt.handled()
    status = interrupt.exit_status(e)
    what = "interrupted" if status == 128 + signal.SIGINT else f"terminated ({signal.Signals(status - 128).name})"
    print(f"olpsim: {what}", file=sys.stderr)
    return status


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        from ..environ import check_environment as check_source_date_epoch

        check_source_date_epoch()  # before any command imports numpy.f2py, which reads SOURCE_DATE_EPOCH
        check_environment()  # olpsim's own variables (the reader's timeout, ...)
        return int(args.func(args) or 0)
    except Exception as e:
        if received() is not None:  # an error that the interruption caused (a half-imported library, say)
            return _interrupted(None)
        if isinstance(e, OlpsimError):  # one line, whatever the message holds (a key or name with a newline)
            print(f"olpsim: error: {_one_line(str(e))}", file=sys.stderr)
            return e.exit_status
        if isinstance(e, BrokenPipeError):
            return 0
        if isinstance(e, OSError) and e.filename is not None:
            # the system refused a file that no check named first (a full disk, a permission): bad input
            print(f"olpsim: error: {_one_line(str(e.filename))}: {e.strerror or e}", file=sys.stderr)
            return 2
        return _internal(e)  # a bug: one line, no traceback unless asked for
    except (KeyboardInterrupt, Terminated) as e:  # nothing is left written (olpsim.interrupt, console)
        return _interrupted(e)


def check_environment() -> None:
    """The environment variables olpsim reads, checked before a command starts: a bad value is an
    :class:`~olpsim.errors.InputError` naming the variable (exit 2).

    ``SOURCE_DATE_EPOCH`` is read by the programs' header and the HTML report, and also by numpy's
    ``f2py``, which scipy imports on the way: there a malformed value was a ValueError from a
    library's import (exit 3). An integer number of seconds whose date has a four-digit year is
    accepted; an empty value means unset, as for the header, and is removed from the environment so
    that no library reads it as a number; anything else is refused here.
    ``MUJOCO_GL`` is read by MuJoCo's import, which raises a RuntimeError (exit 3) on a value it does
    not know: on Linux the values it takes are checked here. ``OLPSIM_READ_TIMEOUT_S``:
    :func:`olpsim.scene.contain.read_timeout`."""
    import datetime as dt
    import os

    from ..errors import InputError
    from ..scene.contain import read_timeout

    raw = os.environ.get("SOURCE_DATE_EPOCH")
    if raw is not None and not raw.strip():
        del os.environ["SOURCE_DATE_EPOCH"]
    elif raw is not None:
        try:
            dt.datetime.fromtimestamp(int(raw), tz=dt.timezone.utc)
        except (ValueError, OverflowError, OSError):
            raise InputError(f"SOURCE_DATE_EPOCH={raw!r}: expected an integer number of seconds since 1970 "
                             "(a date before the year 10000)") from None
    gl = os.environ.get("MUJOCO_GL", "").strip().lower()
    if sys.platform.startswith("linux") and gl not in _MUJOCO_GL_LINUX:
        raise InputError(f"MUJOCO_GL={os.environ['MUJOCO_GL']!r}: MuJoCo takes egl, osmesa, glfw, glx or disable "
                         "on Linux; unset it and olpsim chooses")
    read_timeout()


#: The values of MUJOCO_GL that MuJoCo's import takes on Linux (mujoco/rendering/classic/gl_context.py).
_MUJOCO_GL_LINUX = ("", "disable", "disabled", "off", "false", "0", "enable", "enabled", "on", "true", "1", "glfw",
                    "glx", "egl", "osmesa")


def _internal(e: BaseException) -> int:
    import os
    import traceback

    if os.environ.get("OLPSIM_DEBUG"):
        traceback.print_exception(e)
    print(f"olpsim: internal error: {type(e).__name__}: {_one_line(str(e))} (set OLPSIM_DEBUG=1 for the traceback)",
          file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
