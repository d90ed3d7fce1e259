"""olpsim: off-line robot programming from a CAD assembly, verified before it is emitted.

Data flow (one way): scene -> plan -> ik -> verify -> codegen. The package-level functions are
the pipeline's (:mod:`olpsim.pipeline`; README.md, "Python API"), so a script runs what the
command line runs::

    import olpsim
    cell = olpsim.read("examples/pick_place")
    program = olpsim.plan(cell)           # with the zones the robot's controller can state
    report = olpsim.check(cell)           # plan + solve + verify
    files = olpsim.emit(report, cell)     # rendered, read back, compared

They are imported on first use (PEP 562), so ``import olpsim`` stays light. ``olpsim.plan``
and ``olpsim.verify`` name both a pipeline function and a stage package (``olpsim.plan.ir``,
``olpsim.verify.run``): called, they are the pipeline's function; their attributes are the
package's.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

from .version import __version__

if TYPE_CHECKING:
    from .pipeline import check, emit, plan, read, readback, run, solve, verify

__all__ = ["__version__", "check", "emit", "plan", "read", "readback", "run", "solve", "verify"]

_PIPELINE = ("read", "solve", "emit", "check", "run", "readback")
_STAGE_PACKAGES = ("plan", "verify")


class _Stage:
    """``olpsim.plan`` / ``olpsim.verify``: the pipeline's function when called, the stage package's
    attributes otherwise (``olpsim.plan.ir``)."""

    def __init__(self, name: str):
        self._name = name

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return getattr(importlib.import_module(f"{__name__}.pipeline"), self._name)(*args, **kwargs)

    def __getattr__(self, attr: str) -> Any:
        return getattr(importlib.import_module(f"{__name__}.{self._name}"), attr)

    def __repr__(self) -> str:
        return f"<olpsim.{self._name}: olpsim.pipeline.{self._name} and the package olpsim/{self._name}/>"


class _Package(types.ModuleType):
    """This package, whose ``plan`` and ``verify`` stay the pipeline's functions when the import
    system binds the stage packages of those names to it."""

    def __getattr__(self, name: str) -> Any:
        if name in _PIPELINE:
            return getattr(importlib.import_module(f"{__name__}.pipeline"), name)
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

    def __dir__(self) -> list[str]:
        return sorted(set(globals()) | set(__all__))


_STAGES = {name: _Stage(name) for name in _STAGE_PACKAGES}


def _stage_property(name: str) -> property:
    def get(self: _Package) -> _Stage:
        return _STAGES[name]

    def bind(self: _Package, module: object) -> None:  # the import system binding the stage package
        pass

    return property(get, bind)


for _name in _STAGE_PACKAGES:
    setattr(_Package, _name, _stage_property(_name))

sys.modules[__name__].__class__ = _Package
