"""Lateral stability model of articulated consists (report chapter 2, Model I and Model II).

Coordinates (report Table 2-1, Model II, 9n+8 for n cars): for each truck, front wheelset
lateral and yaw, rear wheelset lateral and yaw, truck frame lateral, yaw and roll; then the
lateral displacement of every joint; then the roll of every car body. Conventional vehicles of
a mixed consist add their body lateral, yaw and roll at the end.

Labels: ``truck3.ws1.y``, ``truck3.ws1.yaw``, ``truck3.ws2.y``, ``truck3.ws2.yaw``,
``truck3.y``, ``truck3.yaw``, ``truck3.roll``, ``joint4.y``, ``car2.roll``, ``conv1.y`` ...

The equations of motion are assembled element by element (:mod:`articss.models.assembly`) from the
elements of report §2.2 rather than by transcribing eq. 2-7..2-25; ``docs/modelling.md`` lists
where the printed equations differ from the assembled ones and why. Speed enters as

    M q'' + (C0 + C1/V + C2 V) q' + K q = B u + (D0 + D1/V + D2 V) w' + E w

with the creep damping in ``C1`` and the wheelset gyroscopic term in ``C2``. ``u`` are the yaw
actuators; ``w`` the track under every wheelset, lateral alignment (m) and cross-level (rad),
which enter through the same wheel-rail element with the track as a moving base
(docs/modelling.md, "Track inputs of the lateral model"). Named physical outputs (car-body floor
accelerations, relative wheelset displacements, wheel-rail and suspension forces) are defined in
:mod:`articss.models.lateral_outputs`. Sign convention:
x forward, y left, z up; yaw positive turning the front to +y; a point ``x`` ahead of a body's cg
and ``h`` below it moves laterally by ``y + x*yaw + h*roll``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..checks import check_speed
from ..compat import legacy_positional
from ..consist import Car, Consist, end_offset
from .assembly import Assembler, Element, check_finite, combine
from .base import SecondOrderModel, TrackInputs
from .lateral_outputs import make_outputs
from .track_input import TRACK_DELAYS, track_state_space

__all__ = ["LateralOptions", "LateralModel", "lateral_model", "dof_labels", "as_model",
           "TRACK_SIGNALS", "GYROSCOPIC"]

#: Spellings of :attr:`LateralOptions.gyroscopic` (the booleans map to the last two).
GYROSCOPIC = ("complete", "report", "none")

#: Track signals of the lateral model: alignment (m) and cross-level (rad).
TRACK_SIGNALS = ("track_alignment", "track_crosslevel")


@dataclass(frozen=True)
class LateralOptions:
    """Modelling choices where the report is ambiguous or mistaken (see docs/modelling.md).

    Attributes
    ----------
    yaw_creep : {"corrected", "printed"}
        Longitudinal creep yaw moment from the rolling-radius difference. ``"corrected"``
        (default): ``-2 a f33 lambda y / r0`` (N m), dimensionally right. ``"printed"``: eq. 2-7
        as printed, ``-2 f33 lambda y / r0``, missing the factor ``a``.
    wheelset_roll : {"consistent", "report"}
        The primary vertical suspension resists the difference of wheelset roll
        (``gamma*y_w/a``) and truck roll. ``"consistent"`` (default) lets that moment do work on
        the wheelset lateral coordinate too (symmetric stiffness, energy-consistent);
        ``"report"`` applies it to the truck roll only, as eq. 2-7/2-12 are printed.
    c_sy_factor : float
        Multiplier of the joint-to-truck lateral damping. 1 (default) as eq. 2-22 and the
        stiffness term; 2 reproduces the ``2 C_sy`` printed in the truck lateral equation.
    gyroscopic : {"complete", "report", "none"}
        Wheelset spin (``Omega = V / r0``) with kinematic roll ``phi_w = gamma y_w / a``.
        ``"complete"`` (default): the yaw moment ``-I_wy V gamma y'/(a r0)`` and its gyroscopic
        partner on the wheelset roll (mapped to ``y_w``), ``C2[y, psi] = -I_wy gamma/(a r0)``,
        which make ``C2`` skew-symmetric (the gyroscopic forces do no work), and the wheelset
        roll inertia ``I_wx (gamma/a)^2`` on ``y_w`` (the track-acceleration part of that
        inertia, ``I_wx c_t''``, is left out). ``"report"`` (also ``True``, the default before
        issue 12): the yaw-row term of eq. 2-7 only, so the speed-dependent damping ``C2`` is
        one-sided and does net work. ``"none"`` (also ``False``): no gyroscopic term. ``True``
        and ``False`` are stored as ``"report"`` and ``"none"``. Effect on the baseline:
        docs/modelling.md.
    """

    yaw_creep: str = "corrected"
    wheelset_roll: str = "consistent"
    c_sy_factor: float = 1.0
    gyroscopic: str = "complete"

    def __post_init__(self):
        g = self.gyroscopic
        if isinstance(g, (bool, np.bool_)):
            # the boolean spellings of the report's form and of no term (kept for callers)
            object.__setattr__(self, "gyroscopic", "report" if g else "none")
        elif g not in GYROSCOPIC:
            raise ValueError("gyroscopic must be 'complete', 'report' (or True) or 'none' "
                             f"(or False), got {g!r}")
        if self.yaw_creep not in ("corrected", "printed"):
            raise ValueError("yaw_creep must be 'corrected' or 'printed'")
        if self.wheelset_roll not in ("consistent", "report"):
            raise ValueError("wheelset_roll must be 'consistent' or 'report'")
        if not np.isfinite(self.c_sy_factor) or self.c_sy_factor < 0:
            raise ValueError("c_sy_factor must be a finite number >= 0")


def dof_labels(consist: Consist) -> tuple[str, ...]:
    """Lateral coordinate labels of ``consist``, in matrix order (report Table 2-1).

    Parameters
    ----------
    consist : Consist

    Returns
    -------
    tuple of str
    """
    labels = []
    for t in consist.trucks:
        n = t.name
        labels += [f"{n}.ws1.y", f"{n}.ws1.yaw", f"{n}.ws2.y", f"{n}.ws2.yaw",
                   f"{n}.y", f"{n}.yaw", f"{n}.roll"]
    labels += [f"{j.name}.y" for j in consist.joints]
    labels += [f"{c.name}.roll" for c in consist.cars if c.kind == "articulated"]
    for c in consist.cars:
        if c.kind == "conventional":
            labels += [f"{c.name}.y", f"{c.name}.yaw", f"{c.name}.roll"]
    return tuple(labels)


class _Body:
    """Rows of a rigid body's lateral, yaw and roll motion, and its point kinematics.

    A wheelset also has ``rel``, its lateral displacement relative to the track under it
    (``y_w - y_t``); its roll is ``Gamma/a * rel + c_t`` (kinematic roll relative to the
    track plus the track's cross-level angle). Rows may contain the track (base) coordinates.
    """

    def __init__(self, y: dict, yaw: dict, roll: dict, rel: dict | None = None,
                 index: int | None = None):
        self.y, self.yaw, self.roll = y, yaw, roll
        self.rel = rel
        self.index = index  # a wheelset's 0-based index in consist order

    def point(self, x: float = 0.0, h: float = 0.0) -> dict:
        """Lateral motion of the point ``x`` ahead of the cg and ``h`` below it."""
        return combine((1.0, self.y), (x, self.yaw), (h, self.roll))


class LateralModel(SecondOrderModel):
    """Assembled lateral model of a consist (a :class:`articss.models.base.SecondOrderModel`).

    Build with :func:`lateral_model`. Matrices are stored in canonical speed form, so
    :meth:`matrices` and :meth:`state_space` at any speed cost no re-assembly.

    Attributes
    ----------
    consist : Consist
    options : LateralOptions
    dof_labels : tuple of str
        Coordinate labels, matrix order.
    M, K, C0, C1, C2 : numpy.ndarray
        ``M q'' + (C0 + C1/V + C2 V) q' + K q = B u + D(V) w' + E w``.
    input_names : tuple of str
        Force inputs: ``truckK.yaw_actuator`` (a torque, N m, in parallel with the yaw dampers
        of truck K: positive turns truck K to positive yaw, right-handed about z up; the
        reaction is shared equally by the car bodies it connects).
    B : numpy.ndarray
        ``n x m`` generalised-force matrix of the inputs.
    wheelset_positions : numpy.ndarray
        Distance (m) of each wheelset behind the leading one.
    track_input_names : tuple of str
        Per-wheelset track inputs ``wsK.y_track`` (m), then ``wsK.crosslevel`` (rad).
    output_names : tuple of str
        Coordinates and the outputs of :mod:`articss.models.lateral_outputs`, with ``_vel`` (m/s,
        rad/s) and ``_acc`` (m/s², rad/s²) derivatives, then the force outputs (N, N m).
    """

    kind = "lateral"
    _outputs_pending = False  # set by __init__ once the coordinate outputs exist

    def __init__(self, consist: Consist, options: LateralOptions | None = None,
                 progress=None):
        self.consist = consist
        self.options = options or LateralOptions()
        # Long builds (10000 cars: tens of seconds) report progress in stages; the fractions
        # are the measured shares of a 2000-car build (element assembly 55 %, sparse
        # matrices and checks 10 %, the named outputs 35 %).
        self._progress = progress
        labels = dof_labels(consist)
        self.dof_labels = labels
        self.wheelset_positions = consist.wheelset_positions()
        n_ws = len(self.wheelset_positions)
        self.track_input_names = tuple(
            [f"ws{k + 1}.y_track" for k in range(n_ws)]
            + [f"ws{k + 1}.crosslevel" for k in range(n_ws)])
        asm = Assembler(labels, self.track_input_names)
        self._asm = asm
        self._assemble(asm)
        self._report(0.55)
        # Sparse throughout (O(n) memory: a 1000-car model's dense matrices would take 3 GB);
        # dense forms are made on first use (SecondOrderModel.M ...).
        mats = {t: asm.sparse(t) for t in ("M", "K0", "C0", "C1", "C2")}
        check_finite({"M": mats["M"], "K": mats["K0"], "C0": mats["C0"], "C1": mats["C1"],
                      "C2": mats["C2"]})
        input_names, B = asm.input_matrix()
        super().__init__(labels, mats["M"], mats["K0"], mats["C0"], mats["C1"], mats["C2"],
                         input_names=input_names, B=B, consist=consist, sparse=mats)
        self._track = None  # the track input matrices, made on first use (track_inputs)
        self._outputs.n_track = len(self.track_input_names)
        self._report(0.65)
        # The named outputs (a fifth of a 10-car build, 0.8 ms) are made on first use: a
        # stability search or a map point never reads them. A build that reports progress
        # makes them now, so that its progress covers the whole model.
        self._outputs_pending = True
        if progress is not None:
            _ = self.outputs
        self._report(1.0)
        self._progress = None

    @property
    def outputs(self):
        """Named outputs (:class:`articss.models.channels.OutputSet`), made on first use."""
        if self._outputs_pending:
            self._outputs_pending = False
            make_outputs(self, None if self._progress is None else (
                lambda f: self._report(0.65 + 0.35 * f)))
        return self._outputs

    @outputs.setter
    def outputs(self, value) -> None:
        self._outputs = value

    def _report(self, fraction: float) -> None:
        if self._progress is not None:
            self._progress(fraction)

    # ------------------------------------------------------------------ track inputs, exports
    def track_inputs(self) -> TrackInputs:
        """Track inputs: lateral alignment and cross-level under every wheelset.

        Returns
        -------
        TrackInputs
            Names ``wsK.y_track`` (m, lateral alignment of the track centreline, +y left)
            then ``wsK.crosslevel`` (rad, track-plane roll angle, positive with the left
            rail high: rail-height difference / (2 a)); signals ``track_alignment``,
            ``track_crosslevel``. The velocity matrix depends on speed (creep ``D1 / V``,
            gyroscopic ``D2 V``; :meth:`TrackInputs.velocity_matrix`).
        """
        if self._track is None:
            # The track moves the base of the wheel-rail elements: its columns are D and E.
            asm = self._asm
            if np.any(asm.base_matrix("M")) or np.any(asm.base_matrix("K1")):
                raise AssertionError("track coordinates must not carry inertia")  # pragma: no cover
            track = TrackInputs(self.track_input_names, -asm.base_matrix("C0"),
                                -asm.base_matrix("K0"), self.wheelset_positions,
                                signals=TRACK_SIGNALS, D1=-asm.base_matrix("C1"),
                                D2=-asm.base_matrix("C2"))
            check_finite({"D": track.D, "E": track.E, "D1": track.D1, "D2": track.D2})
            self._track = track
        return self._track

    @property
    def crosslevel_per_height(self) -> float:
        """Cross-level angle per unit rail-height difference, ``1 / (2 a)`` (rad/m).

        Multiply a cross-level given as a rail-height difference (m) by this (and a PSD in
        m²/Hz by its square) to drive ``track_crosslevel``. Uses the first truck's ``a``.
        """
        return 1.0 / (2.0 * self.consist.trucks[0].values["a"])

    def state_space(self, speed: float | None = None, outputs=None, *legacy,
                    delay: str | None = None, order: int | None = None, prefilter=None,
                    forces: bool | None = None, band_hz: float | None = None):
        """Export the model at ``speed`` as a named ``control.StateSpace``.

        The positional order is ``(speed, outputs)`` as :meth:`VerticalModel.state_space
        <articss.models.vertical.VerticalModel.state_space>`; the rest is keyword-only (a former
        positional ``delay, order, prefilter, forces`` keeps its meaning with a
        ``FutureWarning``). Arguments that do not apply to the requested export raise
        instead of being ignored.

        Parameters
        ----------
        speed : float
            Forward speed (m/s), > 0.
        outputs : str or sequence of str, optional
            ``delay=None``: as :meth:`articss.models.base.SecondOrderModel.state_space` (default
            ``"states"``). Otherwise output names of :attr:`output_names` (default every
            displacement output), or ``"states"`` (every state, named as the states).
        *legacy
            Deprecated positional ``delay, order, prefilter, forces``.
        delay : {None, "none", "pade"}
            ``None`` (default): the stability plant, inputs the yaw actuators only
            (``truckK_yaw_actuator``, N m), states ``[q, q']``, name ``"lateral_<speed>"``.
            ``"none"``: per-wheelset track inputs ``wsK_y_track`` (m) and
            ``wsK_crosslevel`` (rad), each to be driven by its own delayed track.
            ``"pade"``: one input per track signal, ``track_alignment`` (m) and
            ``track_crosslevel`` (rad) at the leading wheelset, the delays realised by a
            per-gap Padé cascade per signal (:func:`articss.models.track_input.track_source`).
        order : int, optional
            Padé order per gap (``delay="pade"`` only; default from ``band_hz``, else
            :data:`articss.models.track_input.DEFAULT_PADE_ORDER`).
        prefilter : control.StateSpace, optional
            Strictly proper track filter with outputs named ``track_alignment`` and
            ``track_crosslevel`` (``delay="pade"``); its inputs become the inputs.
        forces : bool, optional
            With a track delay: append the yaw actuators after the track inputs (default
            True). The stability plant (``delay=None``) always has them.
        band_hz : float, optional
            Highest frequency (Hz) the Padé export must represent (``delay="pade"``):
            chooses the order, or warns (:class:`articss.models.track_input.PadeBandWarning`) if
            ``order`` does not cover it.

        Returns
        -------
        control.StateSpace
            States, inputs and outputs named by :func:`articss.signals.signal_name`
            (``truck1_ws1_y``, ``truck1_ws1_y_dot``, ``truck1_yaw_actuator``,
            ``car5_floor_y_acc``). With track inputs, states ``[prefilter], pade*, <q>``, then
            ``<q>_dot`` (velocities) or ``<q>_dot_less_track`` (``q' - M^-1 D u``, where the
            track reaches: :func:`articss.models.track_input.track_state_names`); a Padé
            export is a :class:`articss.models.track_input.PadeStateSpace` carrying
            ``pade_band`` (:class:`articss.models.track_input.PadeBand`).

        Raises
        ------
        ValueError
            Bad arguments, an argument that does not apply to the requested ``delay``, or
            an output that is improper for a displacement track input (wheelset
            accelerations: the creep damping passes the track velocity straight into
            them); use :meth:`frequency_response` or a strictly proper prefilter.

        See Also
        --------
        control.ss, articss.models.track_input.pade_order
        """
        if legacy:
            old = legacy_positional(
                "LateralModel.state_space", legacy, ("delay", "order", "prefilter", "forces"),
                {"delay": delay, "order": order, "prefilter": prefilter, "forces": forces},
                "pass delay=, order=, prefilter=, forces= by keyword")
            delay = old.get("delay", delay)
            order = old.get("order", order)
            prefilter = old.get("prefilter", prefilter)
            forces = old.get("forces", forces)
        if delay is None:
            extra = [k for k, val in (("order", order), ("prefilter", prefilter),
                                      ("band_hz", band_hz)) if val is not None]
            if forces is False:
                extra.append("forces=False")
            if extra:
                raise ValueError(f"state_space: {extra} apply to a track export only "
                                 "(delay='none' or 'pade'); the stability plant (delay=None) "
                                 "has the yaw actuators as its only inputs")
            return super().state_space(speed, "states" if outputs is None else outputs)
        if delay not in TRACK_DELAYS:
            raise ValueError(f"delay must be None, 'none' or 'pade', got {delay!r}")
        v = check_speed(speed, "state_space(speed)")
        return track_state_space(self, v, delay, order, outputs, prefilter,
                                 True if forces is None else bool(forces), band_hz=band_hz)

    def body_rows(self) -> dict:
        """Rows (``{index: coefficient}``) of every body's motion, for defining outputs.

        Returns
        -------
        dict
            ``{"trucks": {number: body}, "wheelsets": {(truck, k): body}, "cars": {number:
            body}, "joints": {number: row}}``; a body has rows ``y``, ``yaw``, ``roll`` and
            ``point(x, h)``; a wheelset also ``rel`` (relative to the track). Indices at or
            above :attr:`n_dof` are track inputs (column ``index - n_dof``).
        """
        return dict(self._parts)

    def elements(self) -> tuple:
        """Every element the model was assembled from, as recorded.

        Returns
        -------
        tuple of articss.models.assembly.Element
            Spring-dampers (``kind`` ``"primary_lateral"``, ``"primary_yaw"``,
            ``"primary_roll"``, ``"secondary_lateral"``, ``"secondary_yaw"``,
            ``"secondary_roll"``, ``"intercar_yaw"``, ``"intercar_roll"``,
            ``"coupler_lateral"``, ``"coupler_yaw"``; rows ``deflection`` and ``force``,
            values ``k``, ``c``) and one ``"wheel_rail"`` element per wheelset (rows ``y``,
            ``yaw``, ``roll``, ``rel``; the wheelset's contact parameters), in assembly order.
            Row indices at or above :attr:`n_dof` are the track inputs
            (:attr:`track_input_names`). The nonlinear consist (:mod:`articss.nonlinear`)
            evaluates the same elements.
        """
        return tuple(self._asm.elements)

    def suspension_rows(self) -> dict:
        """Deflection rows and coefficients of each truck's secondary connection.

        Returns
        -------
        dict
            ``{truck number: {"lateral": (row, k, c), "yaw": [(side, row, k, c), ...]}}``
            with ``side`` ``"front"`` (the car ahead of the truck) or ``"rear"``.
        """
        return dict(self._suspension)

    def primary_roll_rows(self) -> dict:
        """Deflection and force rows of each wheelset's primary roll element (``c_pz``).

        The deflection row holds track coordinates too (indices ``>= n_dof``: the track
        inputs, in the order of :meth:`track_inputs`): the wheelset's roll follows the track.

        Returns
        -------
        dict
            ``{(truck number, wheelset 1 or 2): (row, force row, lever)}``; the element's
            stiffness and damping are ``lever * k_pz`` and ``lever * c_pz`` (``lever = 2 b^2``,
            m², two axle boxes at +-b).
        """
        return dict(self._primary_roll)

    # ------------------------------------------------------------------ assembly
    def _bodies(self, asm: Assembler):
        c = self.consist
        d = asm.dof
        trucks, wheelsets, cars, joints = {}, {}, {}, {}
        ws = 0
        for t in c.trucks:
            n = t.name
            trucks[t.number] = _Body(d(f"{n}.y"), d(f"{n}.yaw"), d(f"{n}.roll"))
            g_a = t.values["gamma"] / t.values["a"]
            for k in (1, 2):
                ws += 1
                y = d(f"{n}.ws{k}.y")
                cl = d(f"ws{ws}.crosslevel")
                # Lateral displacement in the track plane, whose centreline is at rail level:
                # the axle, r0 above the rails, is carried -r0 c_t by the track's roll.
                rel = combine((1.0, y), (-1.0, d(f"ws{ws}.y_track")), (t.values["r0"], cl))
                roll = combine((g_a, rel), (1.0, cl))
                wheelsets[(t.number, k)] = _Body(y, d(f"{n}.ws{k}.yaw"), roll, rel, ws - 1)
        for j in c.joints:
            joints[j.number] = d(f"{j.name}.y")
        for car in c.cars:
            if car.kind == "articulated":
                yf, yr = joints[car.front_joint], joints[car.rear_joint]
                L = car.length
                y_cg = combine((car.s_r / L, yf), (car.s_f / L, yr))
                yaw = combine((1.0 / L, yf), (-1.0 / L, yr))
                cars[car.number] = _Body(y_cg, yaw, d(f"{car.name}.roll"))
            else:
                n = car.name
                cars[car.number] = _Body(d(f"{n}.y"), d(f"{n}.yaw"), d(f"{n}.roll"))
        return trucks, wheelsets, cars, joints

    def _assemble(self, asm: Assembler) -> None:
        c = self.consist
        trucks, wheelsets, cars, joints = self._bodies(asm)
        # Bodies and suspension elements, kept for the named outputs (lateral_outputs).
        self._parts = {"trucks": trucks, "wheelsets": wheelsets, "cars": cars,
                       "joints": joints}
        self._suspension: dict[int, dict] = {}
        self._primary_roll: dict[tuple[int, int], tuple] = {}

        every = max(1, len(c.trucks) // 20)  # progress at most ~40 times over the two loops
        for i, t in enumerate(c.trucks):
            if i % every == 0:
                self._report(0.35 * i / len(c.trucks))
            v = t.values
            tb = trucks[t.number]
            asm.mass(v["m_t"], tb.y)
            asm.mass(v["i_tz"], tb.yaw)
            asm.mass(v["i_tx"], tb.roll)
            for k, x in ((1, v["d_f"]), (2, -v["d_r"])):
                wb = wheelsets[(t.number, k)]
                asm.mass(v["m_w"], wb.y)
                asm.mass(v["i_wz"], wb.yaw)
                self._primary_roll[(t.number, k)] = self._primary(asm, v, tb, wb, x,
                                                                  f"{t.name}.ws{k}")
                self._creep(asm, v, wb, f"{t.name}.ws{k}")
        for j in c.joints:
            asm.mass(j.mass, joints[j.number])
        for car in c.cars:
            cb = cars[car.number]
            asm.mass(car.values["m_c"], cb.y)
            asm.mass(car.values["i_cz"], cb.yaw)
            asm.mass(car.values["i_cx"], cb.roll)

        for i, t in enumerate(c.trucks):
            if i % every == 0:
                self._report(0.35 + 0.15 * i / len(c.trucks))
            self._truck_connection(asm, t, trucks[t.number], cars, joints)
        # Inter-car yaw and roll connections across each articulation joint (eq. 2-20, 2-25).
        for j in c.joints:
            if j.front_car is None or j.rear_car is None:
                continue
            rear = c.car(j.rear_car)
            fb, rb = cars[j.front_car], cars[j.rear_car]
            cv = rear.values
            asm.spring(cv["k_cz"], cv["c_cz"], combine((1.0, fb.yaw), (-1.0, rb.yaw)),
                       record=_rec("intercar_yaw", j.name, "k_cz", "c_cz"))
            # eq. 2-25 writes 2 k_cx, 2 C_cx (a pair of roll elements)
            asm.spring(2 * cv["k_cx"], 2 * cv["c_cx"], combine((1.0, fb.roll), (-1.0, rb.roll)),
                       record=_rec("intercar_roll", j.name, "k_cx", "c_cx", 2.0))
        for cp in c.couplers:
            self._coupler(asm, cp, cars)

    def _primary(self, asm, v, tb: _Body, wb: _Body, x: float, name: str) -> tuple:
        # Two axle boxes per wheelset at +-b: lateral 2 k_py, yaw 2 k_px b^2, roll 2 k_pz b^2.
        lat = combine((1.0, tb.point(x, v["h4"])), (-1.0, wb.y))
        asm.spring(2 * v["k_py"], 2 * v["c_py"], lat,
                   record=_rec("primary_lateral", name, "k_py", "c_py", 2.0))
        b2 = v["b"] ** 2
        asm.spring(2 * v["k_px"] * b2, 2 * v["c_px"] * b2, combine((1.0, wb.yaw), (-1.0, tb.yaw)),
                   record=_rec("primary_yaw", name, "k_px", "c_px", 2.0 * b2))
        roll = combine((1.0, wb.roll), (-1.0, tb.roll))
        jf = None if self.options.wheelset_roll == "consistent" else combine((-1.0, tb.roll))
        asm.spring(2 * v["k_pz"] * b2, 2 * v["c_pz"] * b2, roll, jf,
                   record=dict(_rec("primary_roll", name, "k_pz", "c_pz", 2.0 * b2),
                               wheelset=wb.index, roll_coef=1.0))
        return roll, (roll if jf is None else jf), 2 * b2

    def _creep(self, asm, v, wb: _Body, name: str) -> None:
        """Kalker linear creep and gravitational stiffness of one wheelset (eq. 2-3..2-7).

        The wheel-rail geometry sees the wheelset relative to the track (``rel``,
        ``roll``), so the same element yields the track inputs (docs/modelling.md, "Track
        inputs of the lateral model").
        """
        f11, f12, f22, f33 = v["f11"], v["f12"], v["f22"], v["f33"]
        a, r0, lam = v["a"], v["r0"], v["conicity"]
        dlt, w = v["delta"], v["w_app"]
        e_y, e_p, rel = wb.y, wb.yaw, wb.rel
        keys = ("f11", "f12", "f22", "f33", "a", "r0", "conicity", "delta", "gamma", "delta0",
                "w_app", "i_wy", "i_wx")
        asm.record(Element("wheel_rail", name, {"y": e_y, "yaw": e_p, "roll": wb.roll,
                                               "rel": rel},
                           {k: float(v[k]) for k in keys}, {k: k for k in keys},
                           wheelset=wb.index, roll_coef=1.0))
        # Lateral motion of the contact points, y_w + r0 phi_w: the lateral creepage is its rate
        # over V minus the yaw (the rail is fixed in space; only the geometry is relative).
        contact = combine((1.0, e_y), (r0, wb.roll))
        # Lateral resultant of the normal forces, -W [(delta_l - delta_r)/2 + phi_w] (eq. 2-5)
        normal = combine((dlt / a, rel), (1.0, wb.roll))
        # lateral force: -2 f11 xi_y - 2 f12 xi_sp + normal-force resultant
        asm.add("C1", 2 * f11, contact, e_y)
        asm.add("K0", -2 * f11, e_p, e_y)
        asm.add("C1", 2 * f12, e_p, e_y)
        asm.add("K0", -2 * f12 * dlt / (a * r0), rel, e_y)
        asm.add("K0", w, normal, e_y)
        # yaw moment: longitudinal creep (rolling-radius difference), lateral and spin creep
        asm.add("C1", 2 * a * a * f33 + 2 * f22, e_p, e_p)
        asm.add("C1", -2 * f12, contact, e_p)
        k_long = 2 * a * f33 * lam / r0 if self.options.yaw_creep == "corrected" else (
            2 * f33 * lam / r0
        )
        asm.add("K0", k_long - 2 * f22 * dlt / (a * r0), rel, e_p)
        asm.add("K0", 2 * f12 - a * w * v["delta0"], e_p, e_p)
        if self.options.gyroscopic != "none":
            # -I_wy Omega d(phi_w)/dt with Omega = V / r0: a C2 (times V) term
            asm.add("C2", v["i_wy"] / r0, wb.roll, e_p)
        if self.options.gyroscopic == "complete":
            # its partner: the roll moment +I_wy Omega d(psi)/dt on the wheelset, doing work
            # through the kinematic roll (rows of wb.roll), so that C2 is skew-symmetric
            asm.add("C2", -v["i_wy"] / r0, e_p, wb.roll)
            # roll inertia through the kinematic roll, coordinate part only (no track term)
            asm.mass(v["i_wx"], {i: c for i, c in wb.roll.items() if i < asm.n})

    def _truck_connection(self, asm, t, tb: _Body, cars, joints) -> None:
        v = t.values
        c = self.consist
        p2 = v["p"] ** 2
        yaw_rows = []
        if t.kind in ("shared", "end"):
            # Joint (or end-car point) to truck, lateral, at h3 above the truck cg (eq. 2-22).
            lat = combine((1.0, tb.point(0.0, -v["h3"])), (-1.0, joints[t.joint]))
            end = _END_KEYS if t.kind == "end" else {}
            asm.spring(v["k_sy"], self.options.c_sy_factor * v["c_sy"], lat,
                       record=_rec("secondary_lateral", t.name, "k_sy", "c_sy",
                                   self.options.c_sy_factor, end))
            rec = {"lateral": (lat, v["k_sy"], self.options.c_sy_factor * v["c_sy"]),
                   "yaw": []}
            for car_no, kk, cc in ((t.front_car, "k_jtf", "c_jtf"), (t.rear_car, "k_jtm", "c_jtm")):
                if car_no is None:
                    continue
                cb = cars[car_no]
                side = "front" if car_no == t.front_car else "rear"
                yaw = combine((1.0, cb.yaw), (-1.0, tb.yaw))
                asm.spring(v[kk], v[cc], yaw,
                           record=_rec("secondary_yaw", f"{t.name}.yaw_{side}", kk, cc, 1.0, end))
                yaw_rows.append(yaw)
                rec["yaw"].append((side, yaw, v[kk], v[cc]))
                asm.spring(2 * v["k_sz"] * p2, 2 * v["c_sz"] * p2,
                           combine((1.0, cb.roll), (-1.0, tb.roll)),
                           record=_rec("secondary_roll", f"{t.name}.roll_{side}", "k_sz", "c_sz",
                                       2.0 * p2, end))
        else:
            car_no = t.front_car if t.front_car is not None else t.rear_car
            car: Car = c.car(car_no)
            cv = car.values
            cb = cars[car_no]
            x_on_car = car.s_f if t.rear_car == car_no else -car.s_r
            lat = combine((1.0, tb.point(0.0, -v["h3"])), (-1.0, cb.point(x_on_car)))
            sec = {k: f"conventional.{k}" for k in ("k_sy", "c_sy", "k_yaw", "c_yaw", "k_sz",
                                                      "c_sz")}
            asm.spring(cv["k_sy"], cv["c_sy"], lat,
                       record=_rec("secondary_lateral", t.name, "k_sy", "c_sy", 1.0, sec))
            side = "front" if t.front_car == car_no else "rear"
            yaw = combine((1.0, cb.yaw), (-1.0, tb.yaw))
            asm.spring(cv["k_yaw"], cv["c_yaw"], yaw,
                       record=_rec("secondary_yaw", f"{t.name}.yaw_{side}", "k_yaw", "c_yaw",
                                   1.0, sec))
            yaw_rows.append(yaw)
            rec = {"lateral": (lat, cv["k_sy"], cv["c_sy"]),
                   "yaw": [(side, yaw, cv["k_yaw"], cv["c_yaw"])]}
            asm.spring(2 * cv["k_sz"] * p2, 2 * cv["c_sz"] * p2,
                       combine((1.0, cb.roll), (-1.0, tb.roll)),
                       record=_rec("secondary_roll", f"{t.name}.roll_{side}", "k_sz", "c_sz",
                                   2.0 * p2, sec))
        self._suspension[t.number] = rec
        # Yaw actuator in parallel with the yaw dampers: a torque u acting on the truck in the
        # right-handed sense (positive u turns the truck to positive yaw) and, in reaction,
        # shared equally by the connected car bodies (yaw rows are car - truck, hence -share).
        share = 1.0 / len(yaw_rows)
        asm.force_input(f"{t.name}.yaw_actuator", combine(*[(-share, r) for r in yaw_rows]))

    def _coupler(self, asm, cp, cars) -> None:
        c = self.consist
        front, rear = c.car(cp.front_car), c.car(cp.rear_car)
        xf = -end_offset(front, "rear", c.params)
        xr = end_offset(rear, "front", c.params)
        fb, rb = cars[front.number], cars[rear.number]
        v = cp.values
        name = f"coupler{c.couplers.index(cp) + 1}"
        sec = {k: f"coupler.{k}" for k in ("k_y", "c_y", "k_yaw", "c_yaw")}
        asm.spring(v["k_y"], v["c_y"], combine((1.0, fb.point(xf)), (-1.0, rb.point(xr))),
                   record=_rec("coupler_lateral", name, "k_y", "c_y", 1.0, sec))
        asm.spring(v["k_yaw"], v["c_yaw"], combine((1.0, fb.yaw), (-1.0, rb.yaw)),
                   record=_rec("coupler_yaw", name, "k_yaw", "c_yaw", 1.0, sec))


#: Parameter keys an end truck's connection values come from (:class:`articss.consist.Truck`).
_END_KEYS = {"k_sy": "k_sy_end", "c_sy": "c_sy_end", "k_jtm": "k_yaw_end", "k_jtf": "k_yaw_end",
             "c_jtm": "c_yaw_end", "c_jtf": "c_yaw_end", "k_sz": "k_sz_end", "c_sz": "c_sz_end"}


def _rec(kind: str, name: str, k_key: str, c_key: str, scale: float = 1.0,
         source: dict | None = None) -> dict:
    """The record of a spring-damper element (:class:`articss.models.assembly.Element`)."""
    source = source or {}
    return {"kind": kind, "name": name, "scale": scale,
            "keys": {"k": source.get(k_key, k_key), "c": source.get(c_key, c_key)}}


def lateral_model(consist: Consist, options: LateralOptions | None = None, *,
                  progress: Callable[[float], None] | None = None, **kw) -> LateralModel:
    """Assemble the lateral stability model of a consist.

    Parameters
    ----------
    consist : Consist
        From :func:`articss.articulated` or :func:`articss.mixed`.
    options : LateralOptions, optional
        Modelling choices; keyword arguments (``yaw_creep=``, ``wheelset_roll=``,
        ``c_sy_factor=``, ``gyroscopic=``) are a shortcut.
    progress : callable, optional
        Called with the fraction of the build done (0..1), ~65 times (a 10000-car build
        takes tens of seconds; a 10-car one ~4 ms).
    **kw
        Fields of :class:`LateralOptions`.

    Returns
    -------
    LateralModel
        Pure dampers; a consist with ``k_series_yaw`` or ``k_series_pz > 0`` warns (its
        series stiffness is :func:`articss.models.series_dampers.series_damper_model`'s).

    Examples
    --------
    >>> import articss
    >>> model = articss.lateral_model(articss.articulated(10))
    >>> model.n_dof
    98
    """
    if options is not None and kw:
        raise TypeError("give either options= or keyword options, not both")
    if options is None:
        options = LateralOptions(**kw)
    if not isinstance(consist, Consist):
        raise TypeError(f"lateral_model needs a Consist, got {type(consist).__name__}")
    if any(t.values.get(k, 0.0) > 0 for t in consist.trucks
           for k in ("k_series_yaw", "k_series_pz")):
        import warnings

        from ..checks import user_stacklevel

        # not silent: the series stiffness adds one state per damper, a first-order model
        warnings.warn("k_series_yaw/k_series_pz > 0: this lateral model has pure dampers; "
                      "articss.models.series_dampers.series_damper_model(consist) puts the "
                      "series stiffness in", UserWarning, stacklevel=user_stacklevel())
    return LateralModel(consist, options, progress=progress)


def as_model(model_or_consist) -> SecondOrderModel:
    """A model of the protocol: a consist is assembled as a lateral model (default options).

    Parameters
    ----------
    model_or_consist : SecondOrderModel or Consist
        Any model of :mod:`articss.models.base`, or a consist.

    Returns
    -------
    SecondOrderModel

    Raises
    ------
    TypeError
        For anything else.
    """
    if isinstance(model_or_consist, Consist):
        return lateral_model(model_or_consist)
    if isinstance(model_or_consist, SecondOrderModel):
        return model_or_consist
    raise TypeError(
        f"expected a Consist or a model (articss.models.base.SecondOrderModel), got "
        f"{type(model_or_consist).__name__}")
