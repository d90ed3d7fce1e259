"""A run that ends without a result, as data: the one-line message, the exit status and the JSON
object that ``--json`` prints and ``olpsim serve`` answers (docs/serve.md, "Errors").

``{"ok": false, "error": {"code", "message", "file", "line"}}``: ``code`` is one of :data:`CODES`;
``file`` and ``line`` are the file (and line) the message names first, when it names one that
exists (``cell.toml``, a program, a points CSV), else null. The command line and the worker both
make it with :func:`failure`, so a tool driving olpsim reads one shape whichever way it runs it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

#: The error codes: bad usage (argparse), bad input (exit 2), an internal error (exit 3, a bug),
#: an interrupted run (130, 143), and a request the worker cannot read (docs/serve.md).
CODES = ("usage", "bad_input", "internal", "interrupted", "bad_request")

#: ``file:line: words`` or ``file: words`` at the start of a message.
_WHERE = re.compile(r"(?P<file>[^:\n]+?)(?::(?P<line>[0-9]+))?: ")

#: The kinds of file olpsim reads: a message starting with such a name names that file, also one
#: that does not exist.
_FILE_TYPES = (".step", ".stp", ".toml", ".csv", ".mod", ".jbi", ".src", ".dat", ".ls", ".script", ".urdf",
               ".json", ".txt")


@dataclass(frozen=True)
class Failure:
    """What a run that failed says: ``status`` is its exit status."""

    status: int
    code: str
    message: str
    file: str | None = None
    line: int | None = None

    def to_json(self) -> dict:
        return {"ok": False, "error": {"code": self.code, "message": self.message, "file": self.file,
                                       "line": self.line}}


def one_line(msg: str) -> str:
    """A message on one line, whatever it holds (a key or a name with a newline)."""
    parts = msg.splitlines()
    return msg if len(parts) <= 1 else " | ".join(p.strip() for p in parts if p.strip())


def where(message: str) -> tuple[str | None, int | None]:
    """The file (and line) a message starts with: a name of a kind olpsim reads, or one that exists."""
    m = _WHERE.match(message)
    if m is None:
        return None, None
    name = m.group("file").strip()
    try:
        named = bool(name) and (Path(name).suffix.lower() in _FILE_TYPES or Path(name).exists())
    except (OSError, ValueError):
        named = False
    if not named:
        return None, None
    return name, int(m.group("line")) if m.group("line") else None


def failure(e: BaseException | str, code: str | None = None, status: int | None = None) -> Failure:
    """The failure of an exception (or of a message with its ``code``): olpsim's own errors and a
    file the system refused are bad input (exit 2), anything else a bug (exit 3)."""
    from ..errors import OlpsimError

    if isinstance(e, str):
        msg = one_line(e)
        file, line = where(msg)
        return Failure(2 if status is None else status, code or "bad_input", msg, file, line)
    if isinstance(e, OlpsimError):
        msg = one_line(str(e))
        file, line = where(msg)
        file = getattr(e, "file", None) or file
        line = getattr(e, "line", None) or line
        return Failure(e.exit_status, code or "bad_input", msg, file, line)
    if isinstance(e, OSError) and e.filename is not None:  # a full disk, a permission: bad input naming the file
        name = one_line(str(e.filename))
        return Failure(2, code or "bad_input", f"{name}: {e.strerror or e}", name, None)
    return Failure(3 if status is None else status, code or "internal",
                   f"{type(e).__name__}: {one_line(str(e))} (set OLPSIM_DEBUG=1 for the traceback)")
