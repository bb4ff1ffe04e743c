"""A progress bar for long commands, on a terminal only (rich draws it on stderr).

``with progress_bar(total, "verify-ffp", enabled=not json_output) as advance: advance(n)``.
Nothing is drawn when ``enabled`` is false (``--json``, ``--format json``) or when stderr
is not a terminal (a pipe, a file, CI, the tests), so the output of a command stays the
same everywhere; ``advance`` is then a no-op costing one call.  ``progress_to`` yields
the callback the simulations take instead, ``progress(done, total)`` with the units done
(a total that differs from the one first given resizes the bar: a job may learn it late).
"""
from __future__ import annotations

import sys
from contextlib import contextmanager

__all__ = ["progress_bar", "progress_to", "shown"]


def shown(enabled: bool = True, stream=None) -> bool:
    """Whether a bar would be drawn: ``enabled`` and ``stream`` (stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    return bool(enabled) and hasattr(stream, "isatty") and stream.isatty()


def _noop(n: int = 1) -> None:
    return None


@contextmanager
def progress_bar(total: int, description: str, enabled: bool = True):
    """Yield ``advance(n=1)``, which moves the bar on by ``n`` of ``total`` units.

    The bar disappears when the block ends (``transient``), leaving the command's own
    output alone.
    """
    if not shown(enabled):
        yield _noop
        return
    from rich.console import Console
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TimeRemainingColumn())
    with Progress(*columns, console=Console(file=sys.stderr), transient=True) as bar:
        task = bar.add_task(description, total=total)

        def advance(n: int = 1) -> None:
            bar.advance(task, n)
        advance.resize = lambda units: bar.update(task, total=units)   # a total learnt late
        yield advance


@contextmanager
def progress_to(total: int, description: str, enabled: bool = True):
    """Yield ``progress(done, total)``, which moves the bar to ``done`` of ``total`` units
    (the ``progress`` of :func:`hostsim.simulate.simulate` and the ISS runs)."""
    with progress_bar(total, description, enabled) as advance:
        done = [0]

        def progress(n, units):
            if units != total and hasattr(advance, "resize"):
                advance.resize(units)
            advance(n - done[0])
            done[0] = n
        yield progress
