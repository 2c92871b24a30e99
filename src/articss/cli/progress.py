"""Progress on stderr for the long steps of a command: a bar with the fraction done and the
elapsed time (:func:`progress_printer`), a line for a step without fractions
(:class:`working`), and :func:`close_progress`, which ``articss.cli.main`` calls after every
command."""

from __future__ import annotations

import sys

__all__ = ["progress_printer", "working", "close_progress"]

#: Progress bars still drawing; :func:`close_progress` ends them (``main`` does, after every
#: command, so that no bar redraws over the command's last line).
_LIVE: list = []


class _Bar:
    """A progress line on stderr, redrawn every ``tick`` seconds with the elapsed time, so that
    a long step without fractions (one eigen-solve, a simulation, a pool of workers starting)
    still shows that it runs."""

    def __init__(self, label: str, tick: float = 1.0):
        import threading
        import time

        self.label, self.frac, self._clock = label, None, time.monotonic
        self.t0 = self._clock()
        self._lock, self._done = threading.Lock(), threading.Event()
        _LIVE.append(self)
        self._draw()
        threading.Thread(target=self._tick, args=(tick,), daemon=True).start()

    def _tick(self, tick: float) -> None:
        while not self._done.wait(tick):
            self._draw()

    def _draw(self, end: bool = False) -> None:
        with self._lock:
            if self._done.is_set() and not end:
                return
            if self.frac is None:
                body = "..."
            else:
                n = int(self.frac * 30)
                body = f"[{'#' * n}{'.' * (30 - n)}] {self.frac * 100:5.1f}%"
            sys.stderr.write(f"\r{self.label} {body} {self._clock() - self.t0:.0f} s\x1b[K"
                             + ("\n" if end else ""))
            sys.stderr.flush()

    def __call__(self, frac: float) -> None:
        self.frac = min(1.0, max(0.0, float(frac)))
        if self.frac >= 1:
            self.close()
        else:
            self._draw()

    def close(self) -> None:
        if not self._done.is_set():
            self._done.set()
            self._draw(end=True)
        if self in _LIVE:
            _LIVE.remove(self)


def progress_printer(label: str):
    """Progress bar on stderr when it is a terminal; silent otherwise.

    The bar shows the fraction done and the elapsed time, and redraws itself every second
    until the fraction reaches 1 (or :func:`close_progress`), so that it moves while a
    single long step runs. The environment variable ``ARTICSS_PROGRESS`` overrides the
    terminal test: ``1`` draws the bars on any stderr (a log file), ``0`` never.

    Parameters
    ----------
    label : str
        Text shown before the bar.

    Returns
    -------
    callable or None
        ``show(fraction)``, or None when stderr is not a terminal.
    """
    import os

    forced = os.environ.get("ARTICSS_PROGRESS", "").strip()
    if forced == "0" or (forced != "1" and not sys.stderr.isatty()):
        return None
    return _Bar(label)


class working:
    """Context of a long step without fractions: ``label ... 12 s`` on stderr while it runs
    (when stderr is a terminal), the line finished when it ends.

    Parameters
    ----------
    label : str
        What runs, e.g. ``"eigenvalues of 3616 states"``.
    """

    def __init__(self, label: str):
        self.label, self._bar = label, None

    def __enter__(self):
        self._bar = progress_printer(self.label)
        return self

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.close()


def close_progress() -> None:
    """End every progress line still drawing (after a command, also one that failed)."""
    for bar in list(_LIVE):
        bar.close()
