"""The ``olpsim serve`` worker this add-on keeps warm: started on first use with the olpsim that
``olpsim freecad install`` recorded (installed.json), one JSON line per request (docs/serve.md).

Pure standard library: FreeCAD's Python has no numpy and never imports olpsim.
"""

from __future__ import annotations

import atexit
import json
import os
import subprocess
import tempfile
import threading

HERE = os.path.dirname(os.path.abspath(__file__))
RECORD = os.path.join(HERE, "installed.json")


class OlpsimError(Exception):
    """olpsim refused the input (exit 2), failed (exit 3) or its worker died: ``error`` holds olpsim's
    structured error (code, message, file, line), ``status`` its exit status."""

    def __init__(self, error: dict, status: int = 2):
        self.error = dict(error)
        self.status = status
        super().__init__(f"olpsim: {self.error.get('message', 'failed')}")


def installed() -> dict:
    """What ``olpsim freecad install`` recorded: the command that runs olpsim, and where its package is."""
    try:
        with open(RECORD, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise OlpsimError({"code": "not_installed", "message": f"{RECORD}: {e}; run `olpsim freecad install` "
                           "again", "file": RECORD, "line": None}) from None


def worker_env(environ, rec: dict) -> dict:
    """The worker's environment: FreeCAD's, without what points a Python at FreeCAD's own (its
    PYTHONPATH and PYTHONHOME; an AppImage's libraries), with the recorded olpsim package on the path."""
    env = {k: v for k, v in environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    if env.get("APPIMAGE"):  # FreeCAD's AppImage points the loader at its own libraries
        env.pop("LD_LIBRARY_PATH", None)
    if rec.get("pythonpath"):  # the olpsim package the install ran from
        env["PYTHONPATH"] = rec["pythonpath"]
    return env


class Worker:
    """One ``olpsim serve`` process; :meth:`ask` sends a request and waits for its answer."""

    def __init__(self, record: dict | None = None):
        rec = installed() if record is None else record
        env = worker_env(os.environ, rec)
        self.log = tempfile.TemporaryFile(mode="w+", encoding="utf-8")  # the worker's stderr, for a crash's message
        self.proc = subprocess.Popen([*rec["command"], "serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self.log, env=env, text=True, encoding="utf-8", bufsize=1)
        self.lock = threading.Lock()
        self.count = 0

    def alive(self) -> bool:
        return self.proc.poll() is None

    def ask(self, op: str, **fields) -> dict:
        """The answer ``{"id", "status", "result", "stderr"}`` to one request; a dead worker raises."""
        with self.lock:
            self.count += 1
            line = json.dumps({"id": self.count, "op": op, **fields})
            try:
                assert self.proc.stdin is not None and self.proc.stdout is not None
                self.proc.stdin.write(line + "\n")
                self.proc.stdin.flush()
                reply = self.proc.stdout.readline()
            except (OSError, ValueError):
                reply = ""
            if not reply:
                raise self._died()
            return json.loads(reply)

    def _died(self) -> OlpsimError:
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.log.seek(0)
        tail = [s for s in self.log.read().splitlines() if s.strip()][-3:]
        said = " | ".join(tail) or "nothing on stderr"
        return OlpsimError({"code": "worker_died", "message": f"the olpsim worker ended (exit {self.proc.returncode}):"
                            f" {said}", "file": None, "line": None}, 3)

    def close(self) -> None:
        if self.alive():
            try:
                self.ask("bye")
            except (OlpsimError, ValueError):
                pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.log.close()


_worker: Worker | None = None


def worker() -> Worker:
    """The warm worker, started (again) when there is none alive."""
    global _worker
    if _worker is None or not _worker.alive():
        _worker = Worker()
    return _worker


def shutdown() -> None:
    """End the worker (FreeCAD's exit does it too)."""
    global _worker
    if _worker is not None:
        _worker.close()
        _worker = None


atexit.register(shutdown)


def call(op: str, **fields) -> tuple[int, dict, list]:
    """``(status, result, stderr lines)`` of one request; exit 2 or 3 raises :class:`OlpsimError`."""
    answer = worker().ask(op, **fields)
    status, result = int(answer.get("status", 3)), answer.get("result") or {}
    if status >= 2:
        raise OlpsimError(result.get("error") or {"code": "internal", "message": str(result)}, status)
    return status, result, list(answer.get("stderr") or [])
