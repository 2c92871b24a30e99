"""Trade-offs between two criteria over a grid of two design parameters, and their Pareto front.

One result type for every two-criterion design study: :class:`Tradeoff` holds the grid of
the two parameters, the criteria and any other quantity computed at each point, the
non-dominated set (:func:`pareto_front`), the base design's point, and draws itself with
:func:`articss.plotting.tradeoff_plot`. The stability-curving trade-off
(:func:`articss.curving.studies.curving_tradeoff`,
:class:`~articss.curving.studies.CurvingTradeoff`) and the yaw-damper trade-off
(:func:`articss.design.lateral_ride.lateral_ride_tradeoff`,
:class:`~articss.design.lateral_ride.LateralTradeoff`) are its subclasses, which only add
the attributes of their study.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..plotting.studies import tradeoff_plot

__all__ = ["Tradeoff", "pareto_mask", "pareto_front", "grid_indices"]


def pareto_mask(objectives) -> np.ndarray:
    """Non-dominated points of a set to be minimised in every column.

    Parameters
    ----------
    objectives : array_like, shape (n, k)
        One row per point (negate a column to maximise it); non-finite rows never qualify.

    Returns
    -------
    numpy.ndarray of bool
        True for points no other point dominates (no worse in every column, better in one).
    """
    f = np.asarray(objectives, dtype=float)
    ok = np.all(np.isfinite(f), axis=1)
    mask = ok.copy()
    for i in np.flatnonzero(ok):
        others = f[ok]
        dom = np.all(others <= f[i], axis=1) & np.any(others < f[i], axis=1)
        mask[i] = not dom.any()
    return mask


def pareto_front(maximised, minimised, valid=None) -> tuple[tuple[int, int], ...]:
    """Grid indices of the non-dominated points of a two-criterion grid.

    Parameters
    ----------
    maximised : array_like, shape (n0, n1)
        The criterion to maximise (e.g. the critical speed).
    minimised : array_like, shape (n0, n1)
        The criterion to minimise (e.g. an RMS or an angle of attack); non-finite points
        never qualify.
    valid : array_like of bool, shape (n0, n1), optional
        Points that may be on the front (default all).

    Returns
    -------
    tuple of (int, int)
        The front, by increasing ``maximised``.
    """
    hi = np.asarray(maximised, dtype=float)
    lo = np.asarray(minimised, dtype=float)
    if valid is not None:
        lo = np.where(np.asarray(valid, dtype=bool), lo, np.nan)
    mask = pareto_mask(np.column_stack([-hi.ravel(), lo.ravel()])).reshape(hi.shape)
    front = sorted(zip(*np.nonzero(mask), strict=True), key=lambda ij: hi[ij])
    return tuple((int(i), int(j)) for i, j in front)


def grid_indices(which: str, pareto, shape) -> list[tuple[int, int]]:
    """Grid points of a two-axis trade-off: its Pareto front or every point.

    Parameters
    ----------
    which : {"pareto", "all"}
        The non-dominated set or every grid point (row-major).
    pareto : sequence of (int, int)
        The front's grid indices.
    shape : tuple of int
        Points per axis.

    Returns
    -------
    list of (int, int)

    Raises
    ------
    ValueError
        For another ``which``.
    """
    if which == "pareto":
        return [tuple(p) for p in pareto]
    if which == "all":
        return [(i, j) for i in range(shape[0]) for j in range(shape[1])]
    raise ValueError(f"which must be 'pareto' or 'all', got {which!r}")


@dataclass(frozen=True)
class Tradeoff:
    """Two criteria over a grid of two design parameters, with the Pareto front.

    Attributes
    ----------
    parameters : tuple of (str, str)
        Names of the design parameters of axis 0 and axis 1 (``("k_px", "k_yaw")``).
    units : tuple of (str, str)
        Their units (``("N/m", "N m/rad")``).
    values : tuple of (numpy.ndarray, numpy.ndarray)
        Their values on the grid (axis 0, axis 1).
    criteria : tuple of (str, str)
        Keys of :attr:`data`: the criterion maximised (``"critical_kmh"``) and the one
        minimised (``"rms"``, ``"max_attack"``).
    goals : tuple of (str, str)
        What each criterion stands for (``("stability", "ride")``): the keys of
        :meth:`extremes`.
    data : mapping of str to numpy.ndarray
        ``(n0, n1)`` arrays computed at every point: the two criteria and any others, in SI
        units (what :meth:`points` lists).
    valid : numpy.ndarray of bool
        ``(n0, n1)``: points that may be on the front (False e.g. in flange contact).
    pareto : tuple of (int, int)
        Grid indices of the non-dominated points (max ``criteria[0]``, min
        ``criteria[1]``, valid points only), by increasing ``criteria[0]``.
    nominal : dict
        The base design's point: both parameters and the :attr:`data` values.
    labels : mapping of str to (str, float)
        ``{criterion: (axis label with unit, factor from SI to that unit)}`` of the plot
        (e.g. ``("largest angle of attack (mrad)", 1e3)``); criteria not listed are drawn in
        SI and labelled by name.
    title : str
        Default title of :meth:`plot`.
    """

    parameters: tuple[str, str]
    units: tuple[str, str]
    values: tuple = field(repr=False)
    criteria: tuple[str, str]
    goals: tuple[str, str]
    data: Mapping = field(repr=False)
    valid: np.ndarray = field(repr=False)
    pareto: tuple
    nominal: dict
    labels: Mapping = field(repr=False)
    title: str = field(repr=False)

    @property
    def shape(self) -> tuple[int, int]:
        """Points per axis, ``(n0, n1)``."""
        return (len(self.values[0]), len(self.values[1]))

    def points(self, which: str = "pareto") -> list[dict]:
        """Points as dicts: both parameters and every :attr:`data` value.

        Parameters
        ----------
        which : {"pareto", "all"}
            The non-dominated set (by increasing ``criteria[0]``) or every grid point
            (row-major).

        Returns
        -------
        list of dict
            ``{parameters[0]: ..., parameters[1]: ..., **data}``, floats (bools for boolean
            data).
        """
        idx = grid_indices(which, self.pareto, self.shape)
        p0, p1 = self.parameters
        out = []
        for i, j in idx:
            row = {p0: float(self.values[0][i]), p1: float(self.values[1][j])}
            for name, arr in self.data.items():
                v = np.asarray(arr)[i, j]
                row[name] = bool(v) if np.asarray(arr).dtype == bool else float(v)
            out.append(row)
        return out

    def extremes(self) -> dict:
        """The front's two ends, keyed by :attr:`goals`: the point with the largest
        ``criteria[0]`` and the one with the smallest ``criteria[1]`` (each a point dict,
        :meth:`points`).

        Returns
        -------
        dict
        """
        hi, lo = self.criteria
        pts = self.points()
        return {self.goals[0]: max(pts, key=lambda p: (p[hi], -p[lo])),
                self.goals[1]: min(pts, key=lambda p: (p[lo], -p[hi]))}

    def plot(self, ax=None, title: str | None = None):
        """Both criteria of every grid point, the Pareto front and the nominal point:
        :func:`articss.plotting.tradeoff_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default a new figure).
        title : str, optional
            Default :attr:`title`.

        Returns
        -------
        control.ControlPlot
        """
        return tradeoff_plot(self, ax=ax, title=title)
