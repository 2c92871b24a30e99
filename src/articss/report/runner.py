"""The report collector: items run one by one (a failure becomes an error box), their SVG
and CSV files, the summary rows, and the shared batch of critical-speed searches.
"""

from __future__ import annotations

import functools
import html
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .page import html_table

__all__ = ["ReportError", "Item", "Headline", "Report"]


class ReportError(RuntimeError):
    """Raised by an item that cannot run because an item it depends on failed."""


def _batch_point(params, vmin_kmh, vmax_kmh, key):
    """One planned point of the batch: :func:`articss.studies.sweeps.critical_point` of the
    parameter changes, number of cars and mixed blocks of a :meth:`Report.plan` key."""
    from ..studies.sweeps import critical_point

    changed, n_cars, blocks = key
    return critical_point(dict(changed), n_cars=n_cars, params=params,
                          blocks=list(blocks) if blocks else None, vmin_kmh=vmin_kmh,
                          vmax_kmh=vmax_kmh)


@dataclass
class Item:
    """One report item: its section, id and title, the function writing its HTML body, and
    after :meth:`Report.run` the body, the error (``None`` when it succeeded) and its time."""

    section: str
    id: str
    title: str
    fn: Callable[[], str]
    body: str = ""
    error: str | None = None
    seconds: float = 0.0


@dataclass
class Headline:
    """One row of the summary table: key, label, unit, the report's value and articss's."""

    key: str
    label: str
    unit: str
    report: object = None
    value: object = None
    fmt: str = ".1f"


class Report:
    """One run of the report: collects the items, runs them one by one, writes their files.

    Items are added by :func:`articss.report.lateral.add_lateral_items` and
    :func:`articss.report.vertical.add_vertical_items`; :func:`articss.report.page.render_page`
    renders the page of a finished run.
    """

    def __init__(self, out_dir: Path, params, n_cars: int, quick: bool, n_jobs, progress):
        from ..parameters import Parameters, load_parameters

        self.out = out_dir
        if params is None or isinstance(params, Parameters):
            self.params = params if params is not None else load_parameters()
        else:
            self.params = load_parameters(params)
        self.n = int(n_cars)
        if self.n < 1:
            raise ValueError(f"n_cars must be >= 1, got {n_cars}")
        self.quick = bool(quick)
        self.n_jobs = n_jobs
        self.progress = progress
        self.items: list[Item] = []
        self.figures: list[str] = []
        self.tables: list[str] = []
        self.results: dict = {}
        self.todo: dict = {}
        self.cache: dict = {}
        self._frac = 0.0
        self._current = ""
        self.headline: dict[str, Headline] = {}
        self.batch_info = ""
        # Quick: a narrower search range halves the eigen-solves of each search; the baseline
        # and every report value lie inside it.
        self.vmin, self.vmax = (50.0, 500.0) if self.quick else (20.0, 600.0)
        self.dpi = 80 if self.quick else 110

    # ----------------------------------------------------------------- infrastructure
    def add(self, section, id_, title, fn):
        """Add an item, run later by :meth:`run` in the order added.

        Parameters
        ----------
        section : str
            ``"lateral"`` or ``"vertical"`` (decides the exit status of a failure).
        id_ : str
            Item id, also its HTML anchor (``"fig-2-13"``, ``"table-3-4"``).
        title : str
            Item title shown on the page.
        fn : callable
            ``fn()`` computes the item, writes its files and returns its HTML body (str).
        """
        self.items.append(Item(section, id_, title, fn))

    def head(self, key, label, unit, report=None, fmt=".1f"):
        """Declare a row of the summary table (a key already declared is kept as it is).

        Parameters
        ----------
        key : str
            Key in ``headline.json`` (unit in its name: ``_kmh``, ``_hz``...).
        label : str
            Description shown in the summary table.
        unit : str
            Unit shown (``"km/h"``, ``"Hz"``; ``""`` for none).
        report : object, optional
            The report's value, shown beside articss's; None when the report gives none.
        fmt : str
            Format specification of both values (default ``".1f"``).
        """
        self.headline.setdefault(key, Headline(key, label, unit, report, None, fmt))

    def set_head(self, key, value):
        """Set articss's value of a declared summary row.

        Parameters
        ----------
        key : str
            Key declared by :meth:`head`.
        value : object
            The computed value (unit of the row); None shows it as not computed.
        """
        self.headline[key].value = value

    def need(self, key):
        """The stored result of another item, for an item that depends on it.

        Parameters
        ----------
        key : str
            Key in :attr:`results` (``"baseline"``, ``"vertical"``, ``"fig-2-19"``...).

        Returns
        -------
        object
            The result the item computing it stored.

        Raises
        ------
        ReportError
            If it is missing (that item failed or has not run).
        """
        if key not in self.results:
            raise ReportError(f"needs the result of item {key!r}, which failed")
        return self.results[key]

    def say(self, text: str, frac: float):
        """Report progress to the ``progress`` callback, if any.

        Parameters
        ----------
        text : str
            Message.
        frac : float
            Fraction of the run completed, 0 to 1.
        """
        if self.progress is not None:
            self.progress(text, frac)

    def save(self, fig, name: str, caption: str = "") -> str:
        """Write a figure as ``<out_dir>/<name>.svg`` (vector, text as text) and close it.

        Parameters
        ----------
        fig : matplotlib.figure.Figure
            The figure (``cplt.figure`` of a :class:`control.ControlPlot`).
        name : str
            File stem, also the anchor of the figure when it differs from the current item's
            id.
        caption : str
            Figure caption (plain text, escaped); default none.

        Returns
        -------
        str
            HTML ``<figure>`` showing the SVG, preceded by its anchor when it has one.
        """
        import matplotlib
        import matplotlib.pyplot as plt

        path = self.out / f"{name}.svg"
        # Vector figures, text kept as text (crisp and searchable at any zoom); the page
        # scales them to its text column.
        with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": name}):
            fig.savefig(path, format="svg", bbox_inches="tight")
        plt.close(fig)
        self.figures.append(path.name)
        if not caption:
            caption = f"{name}."
        cap = f"<figcaption>{html.escape(caption)}</figcaption>"
        # Figures grouped in one item (3-19..3-21) get their own anchor.
        anchor = f'<a id="{html.escape(name)}"></a>' if name != self._current else ""
        return anchor + f'<figure><img src="{path.name}" alt="{html.escape(name)}">{cap}</figure>'

    def csv(self, name: str, header, rows) -> str:
        """Write a table as ``<out_dir>/<name>.csv``.

        Parameters
        ----------
        name : str
            File stem.
        header : sequence of str
            Column names.
        rows : iterable of sequence
            Cells; floats written with 10 significant digits, None as an empty cell, anything
            else by ``str``.

        Returns
        -------
        str
            HTML paragraph linking the file.
        """
        path = self.out / f"{name}.csv"
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(",".join(header) + "\n")
            for r in rows:
                fh.write(",".join("" if v is None else (f"{v:.10g}" if isinstance(
                    v, (float, np.floating)) else str(v)) for v in r) + "\n")
        self.tables.append(path.name)
        return f'<p class="files">Data: <a href="{path.name}">{path.name}</a></p>'

    def csv_text(self, name: str, text: str) -> str:
        """Write CSV text already formatted as ``<out_dir>/<name>.csv``.

        Parameters
        ----------
        name : str
            File stem.
        text : str
            The whole file (e.g. :meth:`articss.SensitivityResult.to_csv`).

        Returns
        -------
        str
            HTML paragraph linking the file.
        """
        path = self.out / f"{name}.csv"
        path.write_text(text, encoding="utf-8")
        self.tables.append(path.name)
        return f'<p class="files">Data: <a href="{path.name}">{path.name}</a></p>'

    @staticmethod
    def table(header, rows, cls="cmp") -> str:
        """An HTML table, :func:`articss.report.page.html_table`."""
        return html_table(header, rows, cls)

    def run(self):
        """Run every item in order; an item that raises gets an error box as its body.

        Each item's ``body``, ``error`` (None when it succeeded) and ``seconds`` are set;
        progress is reported through :meth:`say`.
        """
        total = len(self.items)
        for k, item in enumerate(self.items):
            self._frac = k / total
            self._current = item.id
            self.say(f"[{k + 1}/{total}] {item.section}: {item.title}", k / total)
            t0 = time.perf_counter()
            try:
                item.body = item.fn()
            except Exception as exc:  # noqa: BLE001 - every failure becomes an error box
                item.error = f"{type(exc).__name__}: {exc}"
                tb = traceback.format_exc(limit=-3)
                item.body = (f'<div class="error"><strong>This item failed.</strong> '
                             f"{html.escape(item.error)}<pre>{html.escape(tb)}</pre></div>")
                self.say(f"    FAILED: {item.error}", (k + 1) / total)
            item.seconds = time.perf_counter() - t0
        self.say("done", 1.0)

    # ----------------------------------------------------------------- helpers
    def consist(self, n=None, params=None):
        """A Model II articulated consist of the run.

        Parameters
        ----------
        n : int, optional
            Number of articulated cars; default the run's ``n_cars``.
        params : Parameters, optional
            Parameter set; default the run's.

        Returns
        -------
        Consist
        """
        from ..consist import articulated

        return articulated(self.n if n is None else n, "II", params or self.params)

    def check_mixed(self):
        """Build the run's mixed consist once (its overrides are checked like the others').

        Raises
        ------
        ConsistError
            A per-element override naming an element the mixed consist does not have.
        """
        from ..consist import mixed

        mixed(self.mixed_blocks(), self.params)

    def mixed_blocks(self):
        """Blocks of the mixed (TGV-like) consist, as :func:`articss.mixed`.

        Returns
        -------
        list
            A conventional vehicle, ``max(n_cars - 2, 1)`` articulated cars, a conventional
            vehicle.
        """
        return ["conventional", max(self.n - 2, 1), "conventional"]

    # Critical-speed studies. Every item declares its points up front (plan); one parallel
    # batch then computes all distinct points (the nominal point, shared by a dozen sweeps,
    # only once) with studies.critical_point, the pure per-point function studies.sweep runs.
    # Items then read their table from the batch; an item whose points are missing (the batch
    # failed: its own error box says so) computes its sweep with studies.sweep instead.
    @staticmethod
    def _points(key, values, linked):
        vals = sorted(set(float(v) for v in values))
        return [{key: v, **{k: v for k in linked}} for v in vals]

    def _ckey(self, pt, n_cars, blocks):
        changed = tuple(sorted((k, v) for k, v in pt.items() if float(self.params[k]) != v))
        return (changed, n_cars or self.n, tuple(blocks) if blocks else None)

    def plan(self, key, values, linked=(), n_cars=None, blocks=None):
        """Declare the points of a critical-speed sweep for the shared batch (:meth:`run_batch`).

        Parameters
        ----------
        key : str
            Parameter key (``"conicity"``, ``"k_jtm"``...).
        values : sequence of float
            Its values (SI, the unit of the parameter); duplicates are computed once.
        linked : sequence of str
            Further keys set to the same value at each point.
        n_cars : int, optional
            Number of articulated cars; default the run's.
        blocks : sequence, optional
            Mixed consist blocks, as :func:`articss.mixed` (then ``n_cars`` is not used
            for the consist).
        """
        for pt in self._points(key, values, linked):
            self.todo.setdefault(self._ckey(pt, n_cars, blocks), None)

    def run_batch(self):
        """Compute every planned point not yet computed, in parallel (:func:`articss.parallel.run`).

        The results are cached for :meth:`sweep`.

        Returns
        -------
        str
            HTML paragraph: number of searches, speed range, workers and wall time.
        """
        from ..parallel import default_jobs, run

        keys = [k for k in self.todo if k not in self.cache]
        n_jobs = self.n_jobs or default_jobs(len(keys))
        fn = functools.partial(_batch_point, self.params, self.vmin, self.vmax)
        done = [0]

        def progress(frac):
            # the same lines as one per 8 points: every multiple of 8 the chunk passed
            n = round(frac * len(keys))
            for i in range(done[0] // 8 + 1, n // 8 + 1):
                self.progress(f"    critical-speed points {8 * i}/{len(keys)}", self._frac)
            done[0] = n

        t0 = time.perf_counter()
        results = run(fn, keys, n_jobs=n_jobs,
                      progress=progress if self.progress is not None else None)
        self.cache.update(zip(keys, results, strict=True))
        dt = time.perf_counter() - t0
        workers = f"{n_jobs} worker{'s' if n_jobs != 1 else ''}"
        self.batch_info = (f"critical-speed batch: {len(keys)} searches on {workers} "
                           f"in {dt:.1f} s")
        return (f"<p>{len(keys)} distinct critical-speed searches ({self.vmin:g}-{self.vmax:g} "
                "km/h), shared by the studies below.</p>")

    def sweep(self, key, values, linked=(), n_cars=None, blocks=None):
        """Critical speed over one parameter, from the batch's results when they are all there.

        Otherwise (the batch failed or the points were not planned) the sweep is computed
        by :func:`articss.studies.sweep`.

        Parameters
        ----------
        key : str
            Parameter key (``"conicity"``, ``"k_jtm"``...).
        values : sequence of float
            Its values (SI, the unit of the parameter).
        linked : sequence of str
            Further keys set to the same value at each point.
        n_cars : int, optional
            Number of articulated cars; default the run's.
        blocks : sequence, optional
            Mixed consist blocks, as :func:`articss.mixed`.

        Returns
        -------
        StudyTable
            Critical speed (km/h), frequency (Hz), damping ratio and largest element per
            point, the points sorted by value without duplicates.
        """
        from ..studies.sweeps import StudyTable, add_outcome_columns, sweep

        pts = self._points(key, values, linked)
        hits = [self.cache.get(self._ckey(pt, n_cars, blocks)) for pt in pts]
        if any(h is None for h in hits):
            return sweep(key, [pt[key] for pt in pts], n_cars=n_cars or self.n,
                         params=self.params, blocks=blocks, vmin_kmh=self.vmin,
                         vmax_kmh=self.vmax, n_jobs=self.n_jobs, linked=linked)
        cols = {k: np.array([pt[k] for pt in pts], float) for k in (key, *linked)}
        for name in ("critical_speed_kmh", "frequency_hz", "damping_ratio"):
            cols[name] = np.array([np.nan if h[name] is None else h[name] for h in hits], float)
        cols["largest_element"] = np.array([h["largest_element"] or "" for h in hits])
        add_outcome_columns(cols, hits)
        return StudyTable(cols, (key, *linked))

    def picks(self):
        """Cars and joints whose responses the vertical items show: front, middle, rear.

        Returns
        -------
        cars : list of int
            Car numbers (1-based), duplicates removed (fewer than three for short consists).
        joints : list of int
            Joint numbers (1-based), likewise.
        """
        n = self.n
        mid = n // 2 + 1
        cars = list(dict.fromkeys([1, min(mid, n), n]))
        joints = list(dict.fromkeys([1, min(mid, n + 1), n + 1]))
        return cars, joints
