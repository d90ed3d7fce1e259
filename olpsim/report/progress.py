"""Progress bars (rich) on stderr: shown only on a terminal and unless ``quiet``."""

from __future__ import annotations

from contextlib import contextmanager


@contextmanager
def progress_bar(description: str, total: float | None, quiet: bool = False, eta: bool = False):
    """Yields ``step(advance=1, description=None)``; a no-op when quiet or not on a terminal.
    ``eta``: also the time remaining, from the rate so far."""
    from rich.console import Console

    console = Console(stderr=True)
    if quiet or not console.is_terminal:
        yield lambda advance=1, description=None: None
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    cols = [TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn()]
    if eta:
        cols += [TextColumn("ETA"), TimeRemainingColumn()]
    with Progress(*cols, console=console, transient=True) as p:
        task = p.add_task(description, total=total)

        def step(advance=1, description=None):
            if description is None:
                p.update(task, advance=advance)
            else:
                p.update(task, advance=advance, description=description)

        yield step


@contextmanager
def status(message: str, quiet: bool = False):
    """A spinner while one long call runs (verify, model building)."""
    from rich.console import Console

    console = Console(stderr=True)
    if quiet or not console.is_terminal:
        yield
        return
    with console.status(message):
        yield
