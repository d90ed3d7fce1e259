"""How the ``olpsim`` command ends: :func:`end`, without the interpreter's teardown.

A finished command has nothing left to do but exit, yet the interpreter's own finalisation
unloads every extension module it imported, and OpenCASCADE's bindings (OCP) alone take about
0.4 s to unload (issue 29; bench/bench_exit.py, bench/RESULTS.md). :func:`end` does what that
finalisation does that a command needs, in the interpreter's own order, and then leaves with
``os._exit``:

1. the STEP reader's children of this process that are not reaped yet are killed and reaped
   (:func:`olpsim.scene.contain.kill_children`; a finished read has reaped its own already);
2. the threads are joined as at an ordinary exit (``threading._shutdown``: the non-daemon threads
   and the ``concurrent.futures`` pools, whose workers join there);
3. the ``atexit`` handlers run: multiprocessing's (it ends and joins its children), the
   ``weakref.finalize`` clean-ups (temporary folders), logging's;
4. multiprocessing's resource tracker is stopped (it still removes what it tracks), then any child
   process still running is killed and every child reaped: what the command started has
   ended or been waited for by now, so what is left is a library's helper cut short by a signal
   (glfw's import runs a ``python -c`` version check that waits for a line on its stdin: a
   SIGTERM there left it to print a traceback into the command's stderr after the command had
   ended);
5. stdout and stderr are flushed; a flush the system refuses (a full disk) is one line on stderr
   and exit 2 where the command had succeeded; a reader that went away (a broken pipe) is not
   an error, as in :func:`olpsim.cli.main`;
6. ``os._exit(status)``: the command's exit status, unchanged.

Only the command does this (:func:`olpsim.cli.console`); :func:`olpsim.cli.main` called as a
library returns its status and leaves the interpreter to its caller.
"""

from __future__ import annotations

import sys
from typing import NoReturn


def _join_threads() -> None:
    import threading

    shutdown = getattr(threading, "_shutdown", None)  # what Py_FinalizeEx calls first (CPython 3.10-3.13)
    if shutdown is not None:
        shutdown()


def _flush(status: int) -> int:
    """Flush stdout and stderr; the exit status after it (see the module docstring, step 5)."""
    failed = None
    for f in dict.fromkeys((sys.stdout, sys.__stdout__, sys.stderr, sys.__stderr__)):
        if f is None:
            continue
        try:
            f.flush()
        except BrokenPipeError:  # nobody reads any more: nothing to report, as main() says
            pass
        except (OSError, ValueError) as e:  # ValueError: a stream closed under us
            failed = failed or e
    if failed is None:
        return status
    try:
        sys.stderr.write(f"olpsim: error: the output could not be written: {failed}\n")
        sys.stderr.flush()
    except (OSError, ValueError):
        pass
    return 2 if status == 0 else status


def _children() -> list[int]:
    """The pids of this process's children, running or not reaped (Linux: from /proc; elsewhere the
    ones :mod:`subprocess` still tracks)."""
    import os

    me, out = os.getpid(), []
    try:
        entries = os.listdir("/proc")
    except OSError:
        entries = []
    for name in entries:
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as f:
                stat = f.read()
        except OSError:  # gone meanwhile, or not ours to read
            continue
        fields = stat.rsplit(b")", 1)[-1].split()  # after "pid (comm)": state, ppid, ...
        if len(fields) > 1 and int(fields[1]) == me:
            out.append(int(name))
    if not entries:
        import subprocess

        out = [p.pid for p in getattr(subprocess, "_active", []) if getattr(p, "pid", None)]
    return sorted(out)


def _end_children() -> None:
    import os
    import signal

    # multiprocessing's resource tracker (a child once a spawned pool ran: olpsim regress) is told to end
    # and waited for, so it still removes what it tracks; the ordinary exit only closed its pipe
    tracker = getattr(sys.modules.get("multiprocessing.resource_tracker"), "_resource_tracker", None)
    try:
        getattr(tracker, "_stop", lambda: None)()
    except Exception:  # noqa: BLE001 - a private helper of CPython's: without it the tracker is killed below
        pass
    for pid in _children():
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
        try:
            os.waitpid(pid, 0)
        except OSError:  # reaped elsewhere (a host ignoring SIGCHLD)
            pass


def end(status: int) -> NoReturn:
    """End the process with ``status`` once olpsim's own clean-up has run (the module docstring)."""
    import atexit
    import os

    contain = sys.modules.get("olpsim.scene.contain")
    if contain is not None:
        contain.kill_children()
    _join_threads()
    atexit._run_exitfuncs()
    _end_children()
    os._exit(_flush(status))
