"""The one plotting rule of articss: every plot returns a ``control.ControlPlot``.

python-control's plotting functions (``bode_plot``, ``pole_zero_plot`` ...) return a
:class:`control.ControlPlot` holding the figure, the axes array, the lines of each axes and
the legends; articss's report-style figures do the same, so one script restyles every figure
the same way (``cplt.figure``, ``cplt.axes[0, 0]``, ``cplt.lines``, ``cplt.set_plot_title``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["new_axes", "axes_grid", "control_plot"]


def _check_figure_keywords(kw, where: str) -> None:
    """Refuse keywords ``matplotlib.pyplot.subplots`` would not take, also when the caller's
    axes make a new figure unnecessary (a misspelt option must not vanish silently)."""
    import inspect

    import matplotlib.figure
    import matplotlib.pyplot as plt

    known = set(inspect.signature(plt.subplots).parameters)
    known |= set(inspect.signature(matplotlib.figure.Figure.__init__).parameters)
    known |= {"num", "clear"}
    unknown = sorted(set(kw) - known)
    if unknown:
        raise TypeError(f"{where}: unknown keyword(s) {unknown} (they are passed to "
                        "matplotlib.pyplot.subplots)")


def new_axes(ax=None, figsize=(7, 4), **kw):
    """The axes to draw on: ``ax`` itself, or one new axes in a new figure.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Existing axes.
    figsize : (float, float)
        Size (inches) of a new figure.
    **kw
        Passed to ``matplotlib.pyplot.subplots`` for a new figure; checked by name also when
        ``ax`` is given (``TypeError`` for a keyword ``subplots`` does not take).

    Returns
    -------
    matplotlib.axes.Axes
    """
    _check_figure_keywords(kw, "new_axes")
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize, **kw)
    return ax


def axes_grid(axes=None, nrows: int = 1, ncols: int = 1, figsize=(7, 4), **kw) -> np.ndarray:
    """The axes array to draw on: ``axes`` itself, or a new figure of ``nrows x ncols`` axes.

    Parameters
    ----------
    axes : array_like of matplotlib.axes.Axes, optional
        Existing axes (any shape holding ``nrows * ncols`` axes).
    nrows, ncols : int
        Shape of a new grid.
    figsize : (float, float)
        Size (inches) of a new figure.
    **kw
        Passed to ``matplotlib.pyplot.subplots`` (``sharex``, ``constrained_layout`` ...) for
        a new figure; checked by name also when ``axes`` are given.

    Returns
    -------
    numpy.ndarray
        ``(nrows, ncols)`` object array of axes.
    """
    _check_figure_keywords(kw, "axes_grid")
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(nrows, ncols, figsize=figsize, squeeze=False, **kw)
    arr = np.asarray(axes, dtype=object)
    if arr.size != nrows * ncols:
        raise ValueError(f"need {nrows * ncols} axes ({nrows} x {ncols}), got {arr.size}")
    return arr.reshape(nrows, ncols)


def control_plot(axes) -> control.ControlPlot:  # noqa: F821 - lazy import of control
    """Wrap drawn axes as a :class:`control.ControlPlot`.

    Parameters
    ----------
    axes : matplotlib.axes.Axes or array_like of Axes
        The axes of one figure (a 1-D sequence is a column of subplots).

    Returns
    -------
    control.ControlPlot
        ``axes`` as a 2-D array, ``lines[i, j]`` the list of lines of each axes, ``legend``
        the legend of each axes (an array; None where an axes has none).
    """
    import control

    arr = np.array(axes, dtype=object)
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    lines = np.empty(arr.shape, dtype=object)
    legends = np.empty(arr.shape, dtype=object)
    for idx, ax in np.ndenumerate(arr):
        lines[idx] = list(ax.get_lines())
        legends[idx] = ax.get_legend()
    return control.ControlPlot(lines, axes=arr, figure=arr.flat[0].figure, legend=legends)
