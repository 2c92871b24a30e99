"""``articss report``: every result of the report, recomputed, beside the report's own values.

:func:`write_report` (and the ``articss report`` command it backs) writes a directory holding
``index.html`` (self-contained HTML: inline style, no scripts, no external resources), one SVG
per figure and one CSV per table or data set, plus ``headline.json`` (the summary numbers,
machine-readable). The layout follows the report:

* lateral (chapter 2, §2.5): critical speed and mode, kinematic frequencies (Figures 2-10,
  2-11), mode shapes (2-12, 2-20, 2-21), critical speed versus every parameter the report
  varies (2-13..2-19, 2-22..2-25), Table 2-3, wheelset and truck mass, 5 versus 10 cars, a
  mixed (TGV-like) consist, the speed locus and a sensitivity tornado;
* vertical (chapter 3, §3.3): Table 3-3 and mode shapes (3-3..3-5), transfer functions
  (3-6..3-13), Table 3-4, track PSD (3-14), acceleration PSDs (3-15..3-18), RMS along the
  consist (3-19..3-21), one-third-octave RMS against the ISO reduced-comfort boundary
  (3-22..3-25), response to the three discrete irregularities.

Every item shows the report's value beside articss's where the report gives one
(:data:`REPORT_VALUES`, mirrored from ``docs/validation.md``); where the report gives only a
statement, the statement is quoted beside articss's numbers.

Failure policy (robustness matters: this is the README's first command). Every item runs on
its own; an item that raises is replaced in the HTML by an explicit error box naming the
exception, and is listed in ``ReportResult.errors`` and on stderr. Nothing is dropped
silently. The exit status of ``articss report`` is

* 0 when every lateral item succeeded, even if vertical items failed (the vertical model is a
  later, optional part of articss; its failures are shown in the HTML and on stderr),
* 1 when any lateral item failed (the core results of the package are wrong or missing),
* with ``--strict``, 1 when any item at all failed.

Modules: :mod:`~articss.report.lateral` (chapter 2 items), :mod:`~articss.report.vertical`
(chapter 3 items), :mod:`~articss.report.page` (HTML: formatting, badges, tables, the page),
:mod:`~articss.report.contact_items` ("beyond the report: real wheels and rails"),
:mod:`~articss.report.runner` (the collector running the items and writing their files),
:mod:`~articss.calibration.report_values` (the report's own values). The command itself is
:mod:`articss.cli.report`.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from ..calibration.report_values import REPORT_VALUES, G
from ..compat import moved_names
from ..results import jsonable
from .beyond import add_beyond_items, add_curving_arrangement_items
from .contact_items import add_contact_items
from .curving_contact_items import add_contact_curving_items
from .lateral import add_lateral_items
from .nonlinear_items import add_nonlinear_items
from .page import describe_element, render_page
from .runner import Report, ReportError
from .vertical import add_vertical_items

__all__ = ["REPORT_VALUES", "ReportResult", "ReportError", "ReportOutputError", "ItemError",
           "write_report", "prepare_out_dir", "describe_element", "G"]


@dataclass(frozen=True)
class ItemError:
    """One failed report item.

    Attributes
    ----------
    section : str
        ``"lateral"`` or ``"vertical"``.
    item : str
        Item id (``"fig-2-13"``).
    title : str
        Item title.
    message : str
        ``ExceptionType: message``.
    """

    section: str
    item: str
    title: str
    message: str


@dataclass(frozen=True)
class ReportResult:
    """What :func:`write_report` wrote.

    Attributes
    ----------
    out_dir : pathlib.Path
        Output directory.
    index : pathlib.Path
        ``out_dir / "index.html"``.
    headline : Mapping[str, object]
        Summary numbers by key (SI or the unit in the key name: ``_kmh``, ``_hz``, ``_g``);
        ``None`` where the item that computes it failed.
    figures : tuple of str
        SVG figure file names written (relative to ``out_dir``).
    tables : tuple of str
        CSV file names written (relative to ``out_dir``).
    items : tuple of str
        Ids of the items that succeeded (``"fig-2-13"``, ``"table-3-4"``...).
    errors : tuple of ItemError
        Items that failed (each shown as an error box in the HTML).
    elapsed_s : float
        Wall time, s.
    """

    out_dir: Path
    index: Path
    headline: Mapping[str, object]
    figures: tuple[str, ...]
    tables: tuple[str, ...]
    items: tuple[str, ...]
    errors: tuple[ItemError, ...] = ()
    elapsed_s: float = 0.0

    @property
    def lateral_ok(self) -> bool:
        """True when every lateral item succeeded."""
        return not any(e.section == "lateral" for e in self.errors)

    @property
    def ok(self) -> bool:
        """True when every item succeeded."""
        return not self.errors

    def exit_code(self, strict: bool = False) -> int:
        """Exit status of ``articss report`` (see the module docstring).

        Parameters
        ----------
        strict : bool
            ``--strict``: any failed item gives 1, not only a failed lateral item.

        Returns
        -------
        int
            0 or 1.
        """
        if strict:
            return 0 if self.ok else 1
        return 0 if self.lateral_ok else 1



def prepare_out_dir(out_dir) -> Path:
    """Create the report's output directory, or say in one line why it cannot be.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        Directory to write into (created with its parents if needed).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ReportOutputError
        ``out_dir`` is an existing file, lies under a file, or cannot be created or written.
    """
    import os

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ReportOutputError(f"--out {out}: is an existing file, not a directory; give a "
                                "directory (it is created if missing)")
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ReportOutputError(f"--out {out}: {parent} is a file, so no directory "
                                        "can be created under it")
            break
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ReportOutputError(f"--out {out}: cannot create the directory "
                                f"({exc.strerror or exc})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise ReportOutputError(f"--out {out}: the directory is not writable")
    if (out / "index.html").exists() and not os.access(out / "index.html", os.W_OK):
        raise ReportOutputError(f"--out {out}: index.html exists and is not writable")
    return out


class ReportOutputError(ValueError):
    """The report's output directory cannot be used (a file, under a file, not writable)."""


def write_report(out_dir="articss-report", params=None, n_cars: int = 10, quick: bool = False,
                 n_jobs: int | None = None, progress=None) -> ReportResult:
    """Recompute the report's results and write them as an HTML page with SVG figures and CSVs.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        Output directory (created if needed; existing files of the same names are
        overwritten).
    params : Parameters or str or pathlib.Path, optional
        Parameter set or TOML file; default the built-in baseline (report Table 2-2).
    n_cars : int
        Articulated cars of the consist (default 10, the report's).
    quick : bool
        Coarse grids and a 50-500 km/h search range: the same items in well under a minute
        on 2 cores.
    n_jobs : int, optional
        Parallel workers of the critical-speed studies (default one per core).
    progress : callable, optional
        ``progress(message: str, fraction: float)``, called before each item.

    Returns
    -------
    ReportResult
        Headline numbers, files written, failed items. Item failures never raise: they become
        error boxes in the HTML (see the module docstring for the exit-status policy).

    Raises
    ------
    ParameterError, ConsistError
        Bad parameters or consist, before anything is written (no folder is created).
    ReportOutputError
        ``out_dir`` cannot be used (:func:`prepare_out_dir`).
    """
    t0 = time.perf_counter()
    out = Path(out_dir)
    # Parameters and consist first: a report that fails on its inputs leaves no folder.
    r = Report(out, params, n_cars, quick, n_jobs, progress)
    r.consist()
    r.check_mixed()
    prepare_out_dir(out)
    add_lateral_items(r)
    add_vertical_items(r)
    add_beyond_items(r)
    add_curving_arrangement_items(r)
    add_contact_items(r)
    add_contact_curving_items(r)
    add_nonlinear_items(r)
    r.run()
    elapsed = time.perf_counter() - t0
    index = out / "index.html"
    index.write_text(render_page(r, elapsed), encoding="utf-8")
    headline = {k: jsonable(h.value) for k, h in r.headline.items()}
    with open(out / "headline.json", "w", encoding="utf-8") as fh:
        json.dump({"headline": headline,
                   "report": {k: h.report for k, h in r.headline.items()},
                   "errors": [{"item": it.id, "section": it.section, "message": it.error}
                              for it in r.items if it.error],
                   "quick": r.quick, "n_cars": r.n, "elapsed_s": elapsed}, fh, indent=2)
    errors = tuple(ItemError(it.section, it.id, it.title, it.error) for it in r.items
                   if it.error)
    return ReportResult(out, index, MappingProxyType(headline), tuple(r.figures),
                        tuple(r.tables), tuple(it.id for it in r.items if not it.error),
                        errors, elapsed)


# ``articss.report.cmd_report`` moved to :mod:`articss.cli.report`, resolved on demand by
# name (articss.report does not import the command line).
__getattr__ = moved_names(__name__, {"cmd_report": "articss.cli.report:cmd_report"})
