"""One track-input state-space machinery for every model with track inputs.

A model of :mod:`articss.models.base` with track inputs
(:class:`articss.models.channels.TrackInputs`)::

    M q'' + C(V) q' + K q = F f + D(V) u' + E u,    u = per-wheelset track inputs

is exported as a ``control.StateSpace`` by :func:`track_state_space` in three parts:

* the **source** (:func:`track_source`) maps the external inputs ``w`` to the per-wheelset
  inputs ``u``: the identity (``delay="none"``: one input per wheelset and signal), or, for
  ``delay="pade"``, one per-gap Padé cascade (:func:`articss.models.delays.delay_cascade_matrices`)
  per track signal, optionally behind a strictly proper prefilter;
* the **vehicle** (:func:`vehicle_parts`) with states ``x1 = q``, ``x2 = q' - M^-1 D u``, which
  removes the input derivative from the state equation::

      x1' = x2 + M^-1 D u
      x2' = -M^-1 K x1 - M^-1 C x2 + M^-1 (E - C M^-1 D) u + M^-1 F f

* the **outputs** ``y = sum_k Q_k q^(k) + W_k u^(k)``
(:class:`articss.models.channels.OutputTerms`),
  written as ``y = Cv x + Dv u + Dd u' + Ddd u''`` and combined with the source's
  ``u, u', u''``. An output whose ``w'`` or ``w''`` coefficient is not zero is improper (its
  transfer function grows with frequency) and raises ``ValueError`` naming the remedies:
  :meth:`frequency_response`, or a strictly proper prefilter (whose states carry the track
  derivatives).

The vertical and the lateral models both export through this module.

**Padé safety.** A Padé block of order ``m`` follows the phase of ``exp(-j omega tau)`` to
within ``phase_tol`` only below ``omega tau = x_m``
(:func:`articss.models.delays.pade_phase_limit`),
so a cascade is valid only below ``band_hz = x_m / (2 pi tau_max)``, ``tau_max`` the longest
gap between consecutive wheelsets at that speed. Every Padé export carries that band
(:class:`PadeBand`, attribute ``pade_band`` of the returned system, and ``band<f>hz`` in its
name); :func:`pade_order` chooses the order for a wanted band; ``band_hz=`` of
:func:`track_state_space` does so or warns (:class:`PadeBandWarning`) when the given order
does not cover it; :func:`check_pade_band` lets the time-domain and H2 functions warn when an
excitation reaches past the band. The default order :data:`DEFAULT_PADE_ORDER` comes from
measured time-domain errors (docs/vertical.md, "Padé order: band, helper, default").
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass

import control
import numpy as np

from ..checks import check_speed, user_stacklevel
from ..parallel import blas_limits
from ..signals import signal_name, signal_names
from .channels import vehicle_outputs
from .delays import delay_cascade_matrices, pade_phase_error, pade_phase_limit, series_matrices

__all__ = ["track_source", "vehicle_parts", "prefilter_matrices", "track_state_space",
           "TRACK_DELAYS", "DEFAULT_PADE_ORDER", "DEFAULT_PHASE_TOL", "PadeBand",
           "PadeBandWarning", "pade_order", "pade_band_hz", "pade_band", "check_pade_band",
           "export_pade_order", "accumulated_phase_errors", "PadeStateSpace",
           "track_state_names", "LESS_TRACK"]

#: Delay treatments of the track state space.
TRACK_DELAYS = ("none", "pade")

#: Default Padé order per gap of the state-space exports. Measured against the exact-delay
#: simulation (10 m cosine dip, 200 and 300 km/h, docs/vertical.md "Padé order"): the
#: peak error of car and joint accelerations is up to 80 % at order 6, 6-12 % at order 10
#: and at most 3.2 % from order 12 on (the lateral model, alignment dip: 0.1 % at 12).
DEFAULT_PADE_ORDER = 12

#: Phase tolerance (rad) that defines the valid band of a Padé export.
DEFAULT_PHASE_TOL = 0.1

#: Highest order :func:`pade_order` proposes (the balanced section cascade of
#: :mod:`articss.models.delays` was measured accurate to about 1e-10 up to it).
_MAX_ORDER = 40


class PadeBandWarning(UserWarning):
    """A Padé export is used (or requested) beyond the band its order covers."""


@dataclass(frozen=True)
class PadeBand:
    """Validity band of a Padé export: every wheelset's accumulated delay, not one gap's.

    Wheelset ``k`` sees the track through the blocks of the ``k - 1`` gaps ahead of it, and
    the phase errors of the blocks add (each is all-pass and lags less than its delay,
    :func:`articss.models.delays.pade_phase_error`). The band is where the worst of these
    sums, the rear wheelset's, reaches ``phase_tol_rad``: the whole export is within the
    tolerance below it. One gap's band (the limit of the longest block alone) is
    :attr:`gap_band_hz`. Measured on the 10-car lateral model at 300 km/h, order 12: the gap
    band is 14.0 Hz, the export band 12.3 Hz; at 14 Hz the rear wheelset's phase error is
    46 degrees, at 12 Hz 3.8.

    Attributes
    ----------
    order : int
        Padé order per gap.
    longest_delay_s : float
        Longest gap between consecutive wheelsets at the export's speed (s).
    phase_tol_rad : float
        Phase tolerance (rad) defining the band.
    band_hz : float
        Frequency (Hz) below which every wheelset's accumulated phase error is below
        ``phase_tol_rad`` (the band of the whole export; in the system name ``band<f>hz``).
    speed : float
        Speed (m/s) of the export.
    gap_band_hz : float
        Frequency (Hz) below which every single block's phase error is below
        ``phase_tol_rad`` (the longest gap's; before issue 25 this was ``band_hz``).
    gaps_s : tuple of float
        Every gap (s), front to rear.
    """

    order: int
    longest_delay_s: float
    phase_tol_rad: float
    band_hz: float
    speed: float
    gap_band_hz: float = math.nan
    gaps_s: tuple = ()

    def covers(self, f_max_hz: float) -> bool:
        """True if the band reaches ``f_max_hz``.

        Parameters
        ----------
        f_max_hz : float
            Highest frequency of interest (Hz).

        Returns
        -------
        bool
        """
        return float(f_max_hz) <= self.band_hz

    def phase_errors_rad(self, f_hz) -> np.ndarray:
        """Accumulated phase error of every wheelset's Padé-delayed input (rad).

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies (Hz).

        Returns
        -------
        numpy.ndarray
            ``(n_wheelsets, n_f)``; the leading wheelset's row is 0 (no delay), the last
            row the worst.
        """
        return accumulated_phase_errors(self.gaps_s, self.order, 2 * np.pi * np.atleast_1d(
            np.asarray(f_hz, dtype=float)))

    def phase_error_rad(self, f_hz) -> np.ndarray | float:
        """The worst (rear wheelset's) accumulated phase error at ``f_hz`` (rad).

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies (Hz).

        Returns
        -------
        float or numpy.ndarray
            Same shape as ``f_hz``.
        """
        err = np.abs(self.phase_errors_rad(f_hz)).max(axis=0)
        return float(err[0]) if np.ndim(f_hz) == 0 else err

    def order_for(self, f_max_hz: float) -> int:
        """Smallest Padé order whose export band (these gaps) reaches ``f_max_hz``.

        Parameters
        ----------
        f_max_hz : float
            Hz, > 0.

        Returns
        -------
        int

        Raises
        ------
        ValueError
            Above order 40.
        """
        return export_pade_order(self.gaps_s, f_max_hz, self.phase_tol_rad)


def accumulated_phase_errors(gaps_s, order: int, omega) -> np.ndarray:
    """Phase error of each wheelset's input in a per-gap Padé cascade (rad), summed over the
    gaps ahead of it.

    Parameters
    ----------
    gaps_s : sequence of float
        Gaps between consecutive wheelsets (s).
    order : int
        Padé order per gap.
    omega : array_like
        Angular frequencies (rad/s).

    Returns
    -------
    numpy.ndarray
        ``(len(gaps_s) + 1, n_omega)``; row 0 (the leading wheelset) is zero.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    rows = [np.zeros_like(omega)]
    for g in gaps_s:
        rows.append(rows[-1] + pade_phase_error(float(g), order, omega))
    return np.array(rows)


def _export_band_hz(gaps_s, order: int, tol: float) -> tuple[float, float]:
    """(export band, longest gap's band) in Hz: where the rear wheelset's accumulated phase
    error reaches ``tol``, and where the longest block's alone does."""
    gaps = [float(g) for g in gaps_s if g > 0]
    if not gaps:
        return math.inf, math.inf
    gap_band = pade_band_hz(max(gaps), order, tol)
    w_top = 2 * math.pi * gap_band

    def excess(w):
        return float(np.abs(accumulated_phase_errors(gaps, order, [w])[-1, 0])) - tol

    if excess(w_top) <= 0:  # one block (or tolerance met at the grid limit)
        return gap_band, gap_band
    # the summed error grows monotonically: the first grid point past the tolerance brackets
    # the root
    grid = np.linspace(0.0, w_top, 513)[1:]
    err = np.abs(accumulated_phase_errors(gaps, order, grid)[-1])
    k = int(np.argmax(err > tol))
    lo = 0.0 if k == 0 else float(grid[k - 1])
    from scipy.optimize import brentq

    w = brentq(excess, max(lo, 1e-12), float(grid[k]), xtol=1e-10 * w_top, rtol=1e-12)
    return min(w / (2 * math.pi), gap_band), gap_band


def export_pade_order(gaps_s, f_max_hz: float, phase_tol: float = DEFAULT_PHASE_TOL) -> int:
    """Smallest Padé order per gap whose whole cascade stays within ``phase_tol`` to
    ``f_max_hz`` (every wheelset's accumulated phase error; :class:`PadeBand`).

    Parameters
    ----------
    gaps_s : sequence of float
        Gaps between consecutive wheelsets (s).
    f_max_hz : float
        Hz, > 0.
    phase_tol : float
        Phase-error bound (rad).

    Returns
    -------
    int

    Raises
    ------
    ValueError
        Bad arguments or a band needing an order above 40.

    See Also
    --------
    pade_order
    """
    f = float(f_max_hz)
    if not (math.isfinite(f) and f > 0.0):
        raise ValueError(f"f_max_hz must be finite and > 0 Hz, got {f_max_hz!r}")
    tol = _check_tol(phase_tol)
    gaps = tuple(float(g) for g in gaps_s)
    longest = max(gaps, default=0.0)
    # no order below the one a single longest gap needs can cover the cascade
    start = pade_order(longest, f, tol) if longest > 0 else 1
    for m in range(start, _MAX_ORDER + 1):
        if _export_band_hz(gaps, m, tol)[0] >= f:
            return m
    raise ValueError(f"the cascade of {len(gaps)} gaps (longest {longest:.4g} s) needs a Padé "
                     f"order above {_MAX_ORDER} to {f:.4g} Hz within {phase_tol} rad; lower "
                     "the band")


@functools.lru_cache(maxsize=256)
def _limit(order: int, tol: float) -> float:
    return pade_phase_limit(order, tol)


def _check_tol(phase_tol) -> float:
    tol = float(phase_tol)
    if not (math.isfinite(tol) and 0.0 < tol < math.pi):
        raise ValueError(f"phase_tol must be in (0, pi) rad, got {phase_tol!r}")
    return tol


def pade_band_hz(delay_s: float, order: int, phase_tol: float = DEFAULT_PHASE_TOL) -> float:
    """Frequency up to which a Padé block of ``order`` keeps its phase error below the bound.

    Parameters
    ----------
    delay_s : float
        Delay (s), > 0.
    order : int
        Padé order, >= 1.
    phase_tol : float
        Phase-error bound (rad).

    Returns
    -------
    float
        Hz; ``inf`` for a zero delay.

    See Also
    --------
    articss.models.delays.pade_phase_limit, pade_order
    """
    tau = float(delay_s)
    if not (math.isfinite(tau) and tau >= 0.0):
        raise ValueError(f"delay_s must be finite and >= 0 s, got {delay_s!r}")
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 1:
        raise ValueError(f"Padé order must be an integer >= 1, got {order!r}")
    if tau == 0.0:
        return math.inf
    return _limit(int(order), _check_tol(phase_tol)) / (2.0 * math.pi * tau)


def pade_order(delay_s: float, f_max_hz: float, phase_tol: float = DEFAULT_PHASE_TOL) -> int:
    """Smallest Padé order whose phase error stays below ``phase_tol`` up to ``f_max_hz``.

    Parameters
    ----------
    delay_s : float
        The (longest) delay per block (s), >= 0; for a train, the longest gap between
        consecutive wheelsets divided by the speed (:attr:`PadeBand.longest_delay_s`).
    f_max_hz : float
        Highest frequency the export must represent (Hz), > 0.
    phase_tol : float
        Phase-error bound (rad), default 0.1.

    Returns
    -------
    int
        Order >= 1.

    Raises
    ------
    ValueError
        Bad arguments, or a band that needs more than order 40 (split the delay or lower the
        band).

    See Also
    --------
    pade_band_hz, control.pade
    """
    f = float(f_max_hz)
    if not (math.isfinite(f) and f > 0.0):
        raise ValueError(f"f_max_hz must be finite and > 0 Hz, got {f_max_hz!r}")
    for m in range(1, _MAX_ORDER + 1):
        if pade_band_hz(delay_s, m, phase_tol) >= f:
            return m
    raise ValueError(f"a {delay_s:.4g} s delay needs a Padé order above {_MAX_ORDER} to "
                     f"{f:.4g} Hz within {phase_tol} rad; lower the band")


def pade_band(track, speed: float, order: int, phase_tol: float = DEFAULT_PHASE_TOL) -> PadeBand:
    """Validity band of the per-gap Padé cascade of a model's track inputs at ``speed``.

    Parameters
    ----------
    track : TrackInputs
        The model's track inputs (wheelset positions).
    speed : float
        m/s, > 0.
    order : int
        Padé order per gap.
    phase_tol : float
        Phase-error bound (rad).

    Returns
    -------
    PadeBand
        ``band_hz`` of the whole cascade (the rear wheelset's accumulated phase error),
        ``gap_band_hz`` of its longest gap.
    """
    v = check_speed(speed, "pade_band(speed)")
    gaps = np.diff(np.asarray(track.positions, dtype=float)) / v
    tau = float(gaps.max()) if gaps.size else 0.0
    tol = _check_tol(phase_tol)
    band, gap_band = _export_band_hz(gaps, int(order), tol)
    return PadeBand(int(order), tau, float(phase_tol), band, v, gap_band,
                    tuple(float(g) for g in gaps))


def check_pade_band(sys, f_max_hz: float, what: str = "excitation") -> bool:
    """Warn (:class:`PadeBandWarning`) if ``f_max_hz`` lies beyond a Padé export's band.

    Parameters
    ----------
    sys : control.StateSpace or PadeBand
        A Padé export of :func:`track_state_space` (attribute ``pade_band``) or its band; a
        system without the attribute (no Padé delays) passes.
    f_max_hz : float
        Highest frequency the use reaches (Hz).
    what : str
        What reaches it (for the message).

    Returns
    -------
    bool
        True if covered (or no Padé delays).
    """
    band = sys if isinstance(sys, PadeBand) else getattr(sys, "pade_band", None)
    if band is None or band.covers(f_max_hz):
        return True
    need = None
    try:
        need = (band.order_for(f_max_hz) if band.gaps_s else
                pade_order(band.longest_delay_s, f_max_hz, band.phase_tol_rad))
    except ValueError:
        pass
    worst = ""
    if band.gaps_s:
        worst = (f"; at {float(f_max_hz):.3g} Hz the rear wheelset's accumulated phase error "
                 f"is {np.degrees(band.phase_error_rad(float(f_max_hz))):.3g} deg")
    warnings.warn(f"{what} reaches {float(f_max_hz):.3g} Hz but the Padé order {band.order} "
                  f"covers only {band.band_hz:.3g} Hz (every wheelset's accumulated phase "
                  f"error < {band.phase_tol_rad} rad)" + worst
                  + (f"; order {need} covers it" if need else ""), PadeBandWarning,
                  stacklevel=user_stacklevel())
    return False



class PadeStateSpace(control.StateSpace):
    """A Padé export: a ``control.StateSpace`` that keeps its band (:class:`PadeBand`).

    Everything python-control does with a ``StateSpace`` works unchanged. Two things are
    added: indexing (``sys["car2_floor_y_acc", "track_alignment"]``) returns a
    ``PadeStateSpace`` with the same ``pade_band`` (and the state names, which python-control's
    indexing drops), and a frequency response evaluated past the band, by
    ``control.frequency_response(sys, omega)``, ``control.bode_plot(sys)`` or
    ``sys.frequency_response(omega)``, warns (:class:`PadeBandWarning`). python-control's
    arithmetic and ``interconnect`` return plain systems: keep ``band = sys.pade_band`` and
    check them with :func:`check_pade_band` ``(band, f_max_hz)``.

    Parameters
    ----------
    *args
        As ``control.StateSpace`` (``A, B, C, D``).
    pade_band : PadeBand, optional
        The band of the export.
    **kwargs
        As ``control.StateSpace`` (``inputs=``, ``outputs=``, ``states=``, ``name=``).

    Attributes
    ----------
    pade_band : PadeBand or None
    """

    def __init__(self, *args, pade_band: PadeBand | None = None, **kwargs):
        super().__init__(*args, **kwargs)
        self.pade_band = pade_band

    def __getitem__(self, key):
        sub = super().__getitem__(key)
        return PadeStateSpace(sub.A, sub.B, sub.C, sub.D, sub.dt,
                              states=list(self.state_labels), inputs=list(sub.input_labels),
                              outputs=list(sub.output_labels), name=sub.name,
                              pade_band=self.pade_band)

    def frequency_response(self, omega=None, squeeze=None):
        """Frequency response (``control.StateSpace.frequency_response``), one BLAS thread,
        warning past the band.

        Parameters
        ----------
        omega : array_like, optional
            rad/s (default python-control's range).
        squeeze : bool, optional
            As python-control.

        Returns
        -------
        control.FrequencyResponseData
        """
        with blas_limits():  # 700 states: 20x faster single-threaded on 2 cores
            resp = super().frequency_response(omega, squeeze=squeeze)
        if self.pade_band is not None and np.size(resp.omega):
            check_pade_band(self, float(np.max(resp.omega)) / (2 * math.pi),
                            f"the frequency response of {self.name}")
        return resp


def prefilter_matrices(sys, signals):
    """Matrices of a prefilter's track-signal outputs, its state and input names.

    Parameters
    ----------
    sys : control.StateSpace
        Strictly proper at the used outputs. Its outputs named after the track signals
        (``z_track``; ``track_alignment``, ``track_crosslevel``) drive them, and a signal it
        does not name is zero; a one-output system drives the only signal of a
        single-signal model.
    signals : sequence of str
        The model's track signals.

    Returns
    -------
    A, B, C, D : numpy.ndarray
        ``C`` and ``D`` have one row per signal.
    states, inputs : list of str

    Raises
    ------
    ValueError
        Not a StateSpace, a missing signal output, or a feedthrough.
    """
    if not isinstance(sys, control.StateSpace):
        raise ValueError("prefilter must be a control.StateSpace")
    signals = list(signals)
    if len(signals) == 1 and sys.ninputs != 1:
        raise ValueError("prefilter must have one input")
    outs = list(sys.output_labels)
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    if len(signals) == 1:
        s = signals[0]
        k = outs.index(s) if s in outs else (0 if sys.noutputs == 1 else None)
        if k is None:
            raise ValueError(f"prefilter with several outputs must name one {s!r}")
        C, D = np.asarray(sys.C)[k:k + 1], np.asarray(sys.D)[k:k + 1]
    else:  # signals the prefilter does not name are zero
        if not any(s in outs for s in signals):
            raise ValueError(f"prefilter must name at least one output of {signals}")
        C = np.zeros((len(signals), A.shape[0]))
        D = np.zeros((len(signals), B.shape[1]))
        for r, s in enumerate(signals):
            if s in outs:
                C[r], D[r] = np.asarray(sys.C)[outs.index(s)], np.asarray(sys.D)[outs.index(s)]
    if np.any(D != 0):
        raise ValueError(f"prefilter must be strictly proper (D = 0) at its {signals} outputs")
    return A, B, C, D, signal_names(sys.state_labels, "prefilter state"), \
        signal_names(sys.input_labels, "prefilter input")


def _block_diagonal(parts):
    """Block-diagonal ``(A, B, C, D)`` of independent systems (inputs and outputs stacked)."""
    if len(parts) == 1:
        return parts[0]
    out = []
    for k in range(4):
        mats = [p[k] for p in parts]
        r = sum(m.shape[0] for m in mats)
        c = sum(m.shape[1] for m in mats)
        big = np.zeros((r, c))
        i = j = 0
        for m in mats:
            big[i:i + m.shape[0], j:j + m.shape[1]] = m
            i, j = i + m.shape[0], j + m.shape[1]
        out.append(big)
    return tuple(out)


def track_source(track, speed, delay: str, order: int = DEFAULT_PADE_ORDER, prefilter=None):
    """External inputs ``w`` to per-wheelset track inputs ``u``: ``u = Cs xs + Ds w``.

    Parameters
    ----------
    track : TrackInputs
        The model's track inputs.
    speed : float or None
        m/s; needed by ``delay="pade"``.
    delay : {"none", "pade"}
        ``"none"``: ``w = u`` (inputs named after :attr:`TrackInputs.names`). ``"pade"``: one
        input per track signal (at the leading wheelset) and a per-gap Padé cascade each.
    order : int
        Padé order per gap.
    prefilter : control.StateSpace, optional
        Strictly proper system in front of the Padé cascades (``delay="pade"`` only), see
        :func:`prefilter_matrices`; its inputs become the inputs.

    Returns
    -------
    As, Bs, Cs, Ds : numpy.ndarray
    states, inputs : list of str
    """
    m = len(track.names)
    if delay == "none":
        if prefilter is not None:
            raise ValueError("prefilter needs delay='pade' (one input per track signal)")
        return (np.zeros((0, 0)), np.zeros((0, m)), np.zeros((m, 0)), np.eye(m), [],
                [signal_name(n) for n in track.names])
    if delay != "pade":
        raise ValueError(f"delay must be 'none' or 'pade', got {delay!r}")
    v = check_speed(speed, "track_source(speed)")
    gaps = np.diff(track.positions) / v
    cascade = delay_cascade_matrices(gaps, order)
    n_c = cascade[0].shape[0]
    signals = list(track.signals)
    As, Bs, Cs, Ds = _block_diagonal([cascade] * len(signals))
    if len(signals) == 1:
        states = [f"pade{i}" for i in range(n_c)]
    else:
        states = [f"{signal_name(s)}_pade{i}" for s in signals for i in range(n_c)]
    inputs = signals
    if prefilter is not None:
        pf = prefilter_matrices(prefilter, signals)
        As, Bs, Cs, Ds = series_matrices(pf[:4], (As, Bs, Cs, Ds))
        states = pf[4] + states
        inputs = pf[5]
    return As, Bs, Cs, Ds, states, list(inputs)


#: Suffix of a track export's second state where it is not the velocity: ``q' - M^-1 D u``.
LESS_TRACK = "_dot_less_track"


def track_state_names(labels, MiD: np.ndarray) -> list[str]:
    """State names of a track export's vehicle part ``[q, q' - M^-1 D u]``.

    The second state of coordinate ``q`` is its velocity ``<q>_dot`` where the track's
    velocity term does not reach it (the row of ``M^-1 D`` is zero: car bodies, joints), and
    ``<q>_dot_less_track`` (:data:`LESS_TRACK`) where it does (wheelsets, trucks): there it is
    ``q' - M^-1 D u``, the velocity less the track's direct part.

    Parameters
    ----------
    labels : sequence of str
        Coordinate labels.
    MiD : numpy.ndarray
        ``M^-1 D`` (``n x m``).

    Returns
    -------
    list of str
        ``2 n`` names, all by :func:`articss.signals.signal_name`.
    """
    base = signal_names(labels, "state")
    scale = float(np.abs(MiD).max()) if np.size(MiD) else 0.0
    reached = (np.abs(MiD).max(axis=1) > 1e-12 * scale) if scale > 0 else np.zeros(len(base),
                                                                                   dtype=bool)
    return base + [f"{b}{LESS_TRACK if r else '_dot'}" for b, r in zip(base, reached,
                                                                        strict=True)]


def vehicle_parts(model, speed, track, terms):
    """Vehicle realisation with per-wheelset inputs ``u`` and its output matrices.

    Parameters
    ----------
    model : SecondOrderModel
        The model.
    speed : float or None
        m/s (None for a speed-independent model).
    track : TrackInputs
        Its track inputs.
    terms : OutputTerms
        The requested outputs.

    Returns
    -------
    A, B : numpy.ndarray
        States ``[q, q' - M^-1 D u]``; ``B`` maps ``u``.
    Cv, Dv, Dd, Ddd : numpy.ndarray
        ``y = Cv x + Dv u + Dd u' + Ddd u''``. ``Dd`` is non-zero for accelerations of bodies a
        track velocity term touches and for track-velocity feedthroughs; ``Ddd`` for the
        acceleration of a relative displacement.
    MiD : numpy.ndarray
        ``M^-1 D``.
    """
    n, Mi = model.n_dof, model.mass_inverse()
    _, C, K = model.matrices(speed)
    D = track.velocity_matrix(speed)
    MiD = Mi @ D
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    B = np.vstack([MiD, Mi @ (track.E - C @ MiD)])
    Cv, Dv, Dd, Ddd = vehicle_outputs(terms, A, B, MiD, n)
    return A, B, Cv, Dv, Dd, Ddd, MiD


def track_state_space(model, speed, delay: str = "none", order: int | None = None, outputs=None,
                      prefilter=None, forces: bool = False, name: str | None = None, *,
                      band_hz: float | None = None, phase_tol: float = DEFAULT_PHASE_TOL,
                      parts=None):
    """Named ``control.StateSpace`` of a model driven by its track (and force) inputs.

    Parameters
    ----------
    model : SecondOrderModel
        A model with :meth:`track_inputs`.
    speed : float or None
        m/s; needed by ``delay="pade"`` and by a speed-dependent model.
    delay : {"none", "pade"}
        See :func:`track_source`.
    order : int, optional
        Padé order per gap, >= 1 (``delay="pade"`` only). Default: the smallest order
        covering ``band_hz`` if given, else :data:`DEFAULT_PADE_ORDER`.
    outputs : str or sequence of str, optional
        Output names (default all displacement outputs of the model), or ``"states"``:
        every state, named as the states (:func:`track_state_names`).
    prefilter : control.StateSpace, optional
        Strictly proper track filter (``delay="pade"``), see :func:`prefilter_matrices`.
    forces : bool
        Append the model's force inputs after the track input(s); accelerations see them
        directly (feedthrough ``M^-1 F``).
    name : str, optional
        System name (default from the model).
    band_hz : float, optional
        Highest frequency (Hz) the Padé export must represent (``delay="pade"``): chooses
        the order (:func:`pade_order`) or, with ``order``, warns (:class:`PadeBandWarning`)
        if the order does not cover it.
    phase_tol : float
        Phase-error bound (rad) of the band.
    parts : callable, optional
        ``(model, speed, track, terms) -> (A, B, Cv, Dv, Dd, Ddd, MiD, state names)``: a
        vehicle part with more states than ``[q, q' - M^-1 D u]`` after them (a damper's
        series stiffness, :mod:`articss.models.series_dampers`); default
        :func:`vehicle_parts`.

    Returns
    -------
    control.StateSpace
        States ``[prefilter], pade*, <q>``, then ``<q>_dot`` (the velocity) or, where the
        track's velocity term reaches the coordinate, ``<q>_dot_less_track`` (``q' - M^-1 D
        u``; :func:`track_state_names`), all named by :func:`articss.signals.signal_name`;
        named inputs and outputs. With
        ``delay="pade"`` the attribute ``pade_band`` (:class:`PadeBand`) holds the valid band
        and the name reads ``<kind>_pade<order>_band<f>hz_<speed>``.

    Raises
    ------
    ValueError
        Bad arguments, or an output that is improper for the requested inputs.
    """
    track = model.track_inputs()
    if track is None:
        raise ValueError(f"{type(model).__name__} has no track inputs")
    v = check_speed(speed, "track_state_space(speed)") if (speed is not None or delay == "pade"
                               or model.speed_dependent) else None
    # outputs="states": every state an output (the states are named for what they are,
    # track_state_names); the matrices below are built for the default outputs, then replaced
    every_state = isinstance(outputs, str) and outputs == "states"
    terms = model.outputs.terms(None if every_state else outputs, v)
    names = terms.names
    band = None
    if delay == "pade":
        tol = _check_tol(phase_tol)
        if order is None:
            gaps = np.diff(np.asarray(track.positions, dtype=float)) / v
            order = (export_pade_order(gaps, band_hz, tol) if band_hz is not None
                     else DEFAULT_PADE_ORDER)
        band = pade_band(track, v, order, tol)
        if band_hz is not None:
            check_pade_band(band, band_hz, "the requested band")
    elif order is not None or band_hz is not None:
        raise ValueError("order and band_hz apply to delay='pade' only (the delay-free export "
                         "has no Padé blocks)")
    if parts is None:
        A_v, B_v, C_v, D_v, D_d, D_dd, MiD = vehicle_parts(model, v, track, terms)
        states_v = track_state_names(model.dof_labels, MiD)
    else:
        A_v, B_v, C_v, D_v, D_d, D_dd, MiD, states_v = parts(model, v, track, terms)
    As, Bs, Cs, Ds, states_s, inputs = track_source(track, v, delay, order, prefilter)
    # y = Cv xv + Dv u + Dd u' + Ddd u'' with u = Cs xs + Ds w,
    # u' = Cs As xs + Cs Bs w + Ds w',  u'' = Cs As^2 xs + Cs As Bs w + Cs Bs w' + Ds w''.
    second = bool(np.any(D_dd))
    improper = (np.abs(D_d) @ np.abs(Ds)).sum(axis=1) > 0.0
    if second:
        improper |= (np.abs(D_dd) @ np.abs(Cs @ Bs)).sum(axis=1) > 0.0
        improper |= (np.abs(D_dd) @ np.abs(Ds)).sum(axis=1) > 0.0
    if np.any(improper) and not every_state:
        bad = [nm for nm, b in zip(names, improper, strict=True) if b]
        raise ValueError(
            f"outputs {bad} are improper for a displacement input (a track velocity term passes "
            "the input's derivative straight into them, e.g. a damper into a truck's "
            "acceleration, so they grow like omega); use frequency_response(), or "
            "state_space(delay='pade', prefilter=<strictly proper track filter>)")
    ns = As.shape[0]
    nv = A_v.shape[0]
    A = np.zeros((ns + nv, ns + nv))
    A[:ns, :ns] = As
    A[ns:, :ns] = B_v @ Cs
    A[ns:, ns:] = A_v
    B = np.vstack([Bs, B_v @ Ds])
    C = np.hstack([D_v @ Cs + D_d @ Cs @ As, C_v])
    Dm = D_v @ Ds + D_d @ Cs @ Bs
    if second:
        C[:, :ns] += D_dd @ Cs @ As @ As
        Dm = Dm + D_dd @ Cs @ As @ Bs
    if forces:
        # Forces do not pass through the input-derivative term D u', so they enter the
        # x2 = q' - M^-1 D u equation only, and accelerations see M^-1 F directly.
        f_names, F = model.force_inputs()
        MiF = model.mass_inverse() @ F
        n = model.n_dof
        Bf = np.zeros((A.shape[0], F.shape[1]))
        Bf[ns + n:ns + 2 * n] = MiF  # further vehicle states (series dampers) see no force
        Df = np.zeros((len(names), F.shape[1]))
        for i in range(len(names)):
            if terms.pure[i]:
                if terms.orders[i] == 2:
                    Df[i] = terms.rows[i] @ MiF
            elif np.any(terms.Q[2, i]):
                Df[i] = terms.Q[2, i] @ MiF
        B = np.hstack([B, Bf])
        Dm = np.hstack([Dm, Df])
        inputs = list(inputs) + [signal_name(nm) for nm in f_names]
    if name is None:
        vs = v if (delay == "pade" or model.speed_dependent) else None
        # identifiers only, so that interconnect's "<system>_<state>" names stay identifiers
        tag = "delayfree"
        if band is not None:
            f = band.band_hz
            ftag = "inf" if not math.isfinite(f) else (f"{f:.0f}" if f >= 100 else f"{f:.3g}")
            tag = f"pade{order}_band{ftag.replace('.', 'p')}hz"
        name = model.system_name(vs, tag)
    if every_state:
        names = states_s + states_v
        C, Dm = np.eye(A.shape[0]), np.zeros((A.shape[0], B.shape[1]))
    labels = dict(inputs=signal_names(inputs, "input"), outputs=signal_names(names, "output"),
                  states=signal_names(states_s + states_v, "state"), name=name)
    if band is not None:  # the band travels with the system, through indexing too
        return PadeStateSpace(A, B, C, Dm, pade_band=band, **labels)
    return control.ss(A, B, C, Dm, **labels)

