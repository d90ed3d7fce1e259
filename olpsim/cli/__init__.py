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
from typing import NoReturn

from ..interrupt import Terminated, received

#: Command modules, in the order ``olpsim --help`` lists them.
COMMANDS = ["robots", "fk", "inspect", "plan", "ik", "verify", "emit", "preview", "regress", "calibrate", "repair",
            "serve", "freecad", "place", "import_cl"]

EXIT_INTERNAL = 3


class UsageExit(SystemExit):
    """A usage error (exit 2), with argparse's message for ``--json``."""

    def __init__(self, message: str):
        super().__init__(2)
        self.message = message


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors: exit 2 with one line, as argparse does
        self.print_usage(sys.stderr)
        sys.stderr.write(f"olpsim: error: {message}\n")
        raise UsageExit(message)


def build_parser() -> argparse.ArgumentParser:
    from ..version import __version__

    p = _Parser(prog="olpsim", description="Off-line robot programming from a CAD assembly.")
    p.add_argument("--version", action="version", version=f"olpsim {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}_cmd").register(sub)
    return p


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


def console() -> NoReturn:
    """The ``olpsim`` command (console script and ``python -m olpsim``): :func:`run_command`, then the
    process ends with its status, without the interpreter's teardown (:func:`olpsim.cli._exit.end`)."""
    from ._exit import end

    end(run_command())


def run_command() -> int:
    """The command's run, up to its exit status (:func:`console` without the end of the process).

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
    """An interrupted run ends with ``status`` (:func:`olpsim.cli._exit.end`: multiprocessing and the
    other libraries clean up), with SIGINT blocked from here on, so that a second Ctrl-C cannot cut
    that clean-up short. (Before the command ended with ``os._exit``: a library that runs Python
    code through ``PyRun_String`` while importing, pybind11's ``exec``, leaves a KeyboardInterrupt
    raised there marked as unhandled, and the interpreter's ordinary exit then ended itself by
    sending SIGINT to itself, ``exit_sigint``; blocked, that signal could not end it.)"""
    import signal

    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})


def _interrupted(e: BaseException | None, args=None) -> int:
    import signal

    from .. import interrupt
    from .failure import failure

    interrupt.handled()
    status = interrupt.exit_status(e)
    what = "interrupted" if status == 128 + signal.SIGINT else f"terminated ({signal.Signals(status - 128).name})"
    print(f"olpsim: {what}", file=sys.stderr)
    if getattr(args, "json", False):
        _print_failure(failure(what, "interrupted", status))
    return status


def main(argv: list[str] | None = None) -> int:
    """The command's exit status; with ``--json`` a run that fails prints its :class:`~.failure.Failure`
    as a JSON object on stdout too (``{"ok": false, "error": {...}}``, docs/serve.md)."""
    from .failure import failure

    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except UsageExit as e:
        if "--json" in argv:
            _print_failure(failure(e.message, "usage"))
        raise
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
            return _interrupted(None, args)
        if isinstance(e, BrokenPipeError):
            return 0
        # olpsim's own errors and a file the system refused (a full disk, a permission) are bad input;
        # anything else a bug: one line, no traceback unless asked for
        f = failure(e)
        if f.code == "internal":
            _internal(e)
        else:
            print(f"olpsim: error: {f.message}", file=sys.stderr)
        if getattr(args, "json", False):
            _print_failure(f)
        return f.status
    except (KeyboardInterrupt, Terminated) as e:  # nothing is left written (olpsim.interrupt, console)
        return _interrupted(e, args)


def _print_failure(f) -> None:
    from ._out import print_json

    try:
        print_json(f.to_json())
        sys.stdout.flush()
    except (BrokenPipeError, ValueError):  # nobody reads, or stdout is closed: the exit status still says it
        pass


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
    from .failure import failure

    print(f"olpsim: internal error: {failure(e).message}", file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
