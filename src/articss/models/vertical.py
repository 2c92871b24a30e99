"""Vertical (bounce and pitch) forced-response model of articulated consists (report chapter 3).

Coordinates (report Table 3-2, 3(n+1) for an articulated set of n cars): the vertical
displacement of every joint ``jointK.z`` (car bodies follow from their two joints, eq. 3-1),
then the bounce ``truckK.z`` of every truck, then the pitch ``truckK.pitch`` of every truck.
Conventional vehicles of a mixed consist add their body bounce and pitch ``convK.z``,
``convK.pitch`` after the joints.

Sign convention: z up (m), pitch positive nose up (rad); a point ``x`` ahead of a body's cg
moves by ``z + x*pitch`` (so the front joint of a car is ``z_cg + s_f*pitch``, as eq. 3-7).

Wheelsets follow the track; the wheelset displacements ``u`` are the inputs and enter through
the primary springs and dampers (eq. 3-13)::

    M q'' + C q' + K q = D u' + E u,    u_k(t) = z_track(t - tau_k),  tau_k = x_k / V

M, C, K, D, E are speed-independent; speed enters through the delays only. Everything is
assembled element by element with :class:`articss.models.assembly.Assembler` (bodies are rows, each
spring/damper adds ``k J^T J``), which avoids the errata of the printed eq. 3-4..3-14
(``docs/vertical.md`` lists them).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..checks import check_frequencies, check_speed
from ..compat import deprecated_method, legacy_positional, moved_names
from ..consist import Consist, end_offset
from .assembly import Assembler, check_finite, combine
from .base import SecondOrderModel, TrackInputs
from .frequency import batched_solve
from .track_input import track_state_names, track_state_space

__all__ = [
    "VerticalOptions",
    "VerticalModel",
    "vertical_model",
    "vertical_dof_labels",
]


@dataclass(frozen=True)
class VerticalOptions:
    """Modelling choices where the report is silent, damaged or mistaken (docs/vertical.md).

    Attributes
    ----------
    primary : {"box", "wheelset"}
        ``"box"`` (default): ``k_pz``, ``c_pz`` are per axle box, two boxes per wheelset, so
        each wheelset acts on its truck through ``2 k_pz`` and ``2 c_pz`` (as the lateral model
        and the ``2 k_pz b^2`` roll term of eq. 2-7). ``"wheelset"``: one ``k_pz``, ``c_pz``
        per wheelset, as eq. 3-11 is printed.
    secondary_per_end : int
        Secondary springs/dampers ``k_sz``, ``c_sz`` per car end (per side of a truck):
        2 (default, left and right at ``+-p``; the ``2*k_szr`` of eq. 3-7, the ``2 k_sz p^2`` of
        the roll equations) or 1 (eq. 3-11 as printed).
    secondary_lever : {"geometric", "printed"}
        Where the secondary springs act on the car body. ``"geometric"`` (default): directly
        above their seat on the truck, ``a_tf`` ahead / ``a_tr`` behind the truck centre, i.e.
        ``s_r - a_tf`` behind / ``s_f - a_tr`` ahead of the car cg. ``"printed"``: at the
        printed ``c_r`` behind / ``c_f`` ahead of the cg (0.36 m in Table 2-2), which puts the
        springs under the middle of the car and leaves its pitch nearly unsupported.
    end_truck : {"centre", "report"}
        Model II conventional end trucks. ``"centre"`` (default): the end car rests on the
        end truck conventionally, ``secondary_per_end`` springs ``k_sz_end`` at the truck
        centre, under the car's end point (``s_end`` from its cg); §2.4 places the end
        connection "in the transverse plane of the cg of the truck frame". ``"report"``: the
        shared-truck arrangement of eq. 3-11 with only the car-side springs present (at
        ``a_tr``/``a_tf`` off centre), which loads the end truck in pitch.
    """

    primary: str = "box"
    secondary_per_end: int = 2
    secondary_lever: str = "geometric"
    end_truck: str = "centre"

    def __post_init__(self):
        if self.primary not in ("box", "wheelset"):
            raise ValueError("primary must be 'box' or 'wheelset'")
        if self.secondary_per_end not in (1, 2):
            raise ValueError("secondary_per_end must be 1 or 2")
        if self.secondary_lever not in ("geometric", "printed"):
            raise ValueError("secondary_lever must be 'geometric' or 'printed'")
        if self.end_truck not in ("centre", "report"):
            raise ValueError("end_truck must be 'centre' or 'report'")


def vertical_dof_labels(consist: Consist) -> tuple[str, ...]:
    """Vertical coordinate labels of ``consist`` in matrix order (report Table 3-2).

    Parameters
    ----------
    consist : Consist
        The consist.

    Returns
    -------
    tuple of str
        ``jointK.z`` for every joint, ``convK.z``, ``convK.pitch`` for every conventional
        vehicle, ``truckK.z`` for every truck, then ``truckK.pitch`` for every truck.
    """
    labels = [f"{j.name}.z" for j in consist.joints]
    for c in consist.cars:
        if c.kind == "conventional":
            labels += [f"{c.name}.z", f"{c.name}.pitch"]
    labels += [f"{t.name}.z" for t in consist.trucks]
    labels += [f"{t.name}.pitch" for t in consist.trucks]
    return tuple(labels)


class _Body:
    """Rows of a rigid body's bounce and pitch; ``point(x)`` is the point ``x`` ahead of cg."""

    def __init__(self, z: dict, pitch: dict):
        self.z, self.pitch = z, pitch

    def point(self, x: float = 0.0) -> dict:
        return combine((1.0, self.z), (x, self.pitch))


class VerticalModel(SecondOrderModel):
    """Assembled vertical model of a consist (a :class:`articss.models.base.SecondOrderModel`).

    Build with :func:`vertical_model`.

    Attributes
    ----------
    consist : Consist
    options : VerticalOptions
    dof_labels : tuple of str
        Coordinate labels, matrix order.
    M, C, K : numpy.ndarray
        Mass (kg, kg m), damping (N s/m ...) and stiffness (N/m ...) matrices.
    D, E : numpy.ndarray
        ``n x n_ws`` input matrices of the wheelset velocities and displacements (eq. 3-13).
    input_names : tuple of str
        ``wsK.z``, K = 1..2·(number of trucks), front to rear.
    wheelset_positions : numpy.ndarray
        Distance (m) of each wheelset behind the leading one.
    output_names : tuple of str
        Every named output: coordinates, ``carK.z``, ``carK.pitch``, extra points, and each
        with ``_vel`` (m/s, rad/s) and ``_acc`` (m/s², rad/s²) suffixes.

    Notes
    -----
    Unlike the lateral model, :attr:`input_names` are the per-wheelset *track* inputs; the
    force inputs are :meth:`force_inputs`.
    """

    kind = "vertical"
    mode_kind = "vertical"

    def __init__(self, consist: Consist, options: VerticalOptions | None = None,
                 extra_points: Mapping[str, tuple[int, float]] | None = None):
        self.consist = consist
        self.options = options or VerticalOptions()
        labels = vertical_dof_labels(consist)
        self.dof_labels = labels
        asm = Assembler(labels)
        self._asm = asm
        self._bodies = self._make_bodies(asm)
        self.wheelset_positions = consist.wheelset_positions()
        n_ws = len(self.wheelset_positions)
        self.input_names = tuple(f"ws{k + 1}.z" for k in range(n_ws))
        self.D = np.zeros((asm.n, n_ws))
        self.E = np.zeros((asm.n, n_ws))
        self._assemble(asm)
        M, C, K = asm.dense("M"), asm.dense("C0"), asm.dense("K0")
        check_finite({"M": M, "C": C, "K": K, "D": self.D, "E": self.E})
        super().__init__(labels, M, K, C, consist=consist)
        self.input_names = tuple(f"ws{k + 1}.z" for k in range(n_ws))
        self._make_outputs()
        for name, (car, x) in (extra_points or {}).items():
            self.point_output(car, x, name=name)

    # ------------------------------------------------------------------ assembly
    def _make_bodies(self, asm: Assembler):
        c = self.consist
        d = asm.dof
        trucks = {t.number: _Body(d(f"{t.name}.z"), d(f"{t.name}.pitch")) for t in c.trucks}
        joints = {j.number: d(f"{j.name}.z") for j in c.joints}
        cars = {}
        for car in c.cars:
            if car.kind == "articulated":
                zf, zr = joints[car.front_joint], joints[car.rear_joint]
                L = car.length
                # eq. 3-1: z_cg = (s_r z_f + s_f z_r)/L, pitch = (z_f - z_r)/L
                cars[car.number] = _Body(combine((car.s_r / L, zf), (car.s_f / L, zr)),
                                         combine((1.0 / L, zf), (-1.0 / L, zr)))
            else:
                cars[car.number] = _Body(d(f"{car.name}.z"), d(f"{car.name}.pitch"))
        return {"trucks": trucks, "joints": joints, "cars": cars}

    def _assemble(self, asm: Assembler) -> None:
        c, opt = self.consist, self.options
        trucks, joints, cars = (self._bodies[k] for k in ("trucks", "joints", "cars"))
        n_sec = opt.secondary_per_end
        n_box = 2 if opt.primary == "box" else 1
        for car in c.cars:
            cb = cars[car.number]
            asm.mass(car.values["m_c"], cb.z)
            # +I/L^2 on the joint rows: eq. 3-4/3-5 print the pitch inertia with a minus sign.
            asm.mass(car.values["i_cy"], cb.pitch)
        for j in c.joints:
            asm.mass(j.mass, joints[j.number])
        ws = 0
        for t in c.trucks:
            v = t.values
            tb = trucks[t.number]
            asm.mass(v["m_t"], tb.z)
            asm.mass(v["i_ty"], tb.pitch)
            # Primary suspension: truck point above each wheelset minus the wheelset (input).
            for x in (v["d_f"], -v["d_r"]):
                j = tb.point(x)
                k, cc = n_box * v["k_pz"], n_box * v["c_pz"]
                asm.spring(k, cc, j)
                for i, coef in j.items():
                    self.E[i, ws] += k * coef
                    self.D[i, ws] += cc * coef
                ws += 1
            self._secondary(asm, t, tb, cars, joints, n_sec)
        # Inter-car pitch connection across each articulation joint (eq. 3-8, M_c).
        for j in c.joints:
            if j.front_car is None or j.rear_car is None:
                continue
            cv = c.car(j.rear_car).values
            asm.spring(cv["k_cy"], cv["c_cy"],
                       combine((1.0, cars[j.front_car].pitch), (-1.0, cars[j.rear_car].pitch)))
        for cp in c.couplers:
            front, rear = c.car(cp.front_car), c.car(cp.rear_car)
            xf = -end_offset(front, "rear", c.params)
            xr = end_offset(rear, "front", c.params)
            asm.spring(cp.values["k_z"], cp.values["c_z"],
                       combine((1.0, cars[front.number].point(xf)),
                               (-1.0, cars[rear.number].point(xr))))

    def _secondary(self, asm, t, tb: _Body, cars, joints, n_sec: int) -> None:
        v = t.values
        c, opt = self.consist, self.options
        if t.kind == "conventional":
            car_no = t.front_car if t.front_car is not None else t.rear_car
            car = c.car(car_no)
            x_on_car = car.s_f if t.rear_car == car_no else -car.s_r
            cv = car.values
            asm.spring(n_sec * cv["k_sz"], n_sec * cv["c_sz"],
                       combine((1.0, cars[car_no].point(x_on_car)), (-1.0, tb.z)))
            return
        # Joint (or Model II end point) to truck centre, k_s / c_s (F_s of eq. 3-11).
        asm.spring(v["k_s"], v["c_s"], combine((1.0, joints[t.joint]), (-1.0, tb.z)))
        if t.kind == "end" and opt.end_truck == "centre":
            # Conventional end truck: springs at the truck centre under the end point.
            asm.spring(n_sec * v["k_sz"], n_sec * v["c_sz"],
                       combine((1.0, joints[t.joint]), (-1.0, tb.z)))
            return
        # Car ahead rests on the front half (a_tf ahead of the truck centre), the car behind
        # on the rear half (a_tr behind). Deflection = body point - truck point (eq. 3-11 with
        # one sign for stiffness and damping).
        for car_no, x_truck in ((t.front_car, v["a_tf"]), (t.rear_car, -v["a_tr"])):
            if car_no is None:
                continue
            car = c.car(car_no)
            if opt.secondary_lever == "geometric":
                x_car = (car.s_f if car_no == t.rear_car else -car.s_r) + x_truck
            else:
                x_car = car.values["c_f"] if car_no == t.rear_car else -car.values["c_r"]
            asm.spring(n_sec * v["k_sz"], n_sec * v["c_sz"],
                       combine((1.0, cars[car_no].point(x_car)), (-1.0, tb.point(x_truck))))

    # ------------------------------------------------------------------ outputs
    def _make_outputs(self) -> None:
        for car in self.consist.cars:
            if car.kind == "articulated":
                cb = self._bodies["cars"][car.number]
                self.outputs.add(f"{car.name}.z", cb.z)
                self.outputs.add(f"{car.name}.pitch", cb.pitch)

    def point_output(self, car: int | str, x_from_cg: float, name: str | None = None) -> str:
        """Define a named output: vertical motion of a point on a car body.

        Parameters
        ----------
        car : int or str
            Articulated car number (1 = front articulated car) or car name (``"car3"``,
            ``"conv1"``).
        x_from_cg : float
            Position of the point ahead of the car's cg (m; negative = behind).
        name : str, optional
            Output name; default ``"carK.x{x_from_cg:+g}"``.

        Returns
        -------
        str
            The output name; ``name + "_vel"`` and ``name + "_acc"`` are defined too.
        """
        x = float(x_from_cg)
        if not np.isfinite(x):
            raise ValueError(f"x_from_cg must be finite, got {x_from_cg!r}")
        cars = {c.name: c for c in self.consist.cars}
        key = f"car{car}" if isinstance(car, (int, np.integer)) else str(car)
        if key not in cars:
            raise ValueError(f"unknown car {car!r}; cars: {', '.join(cars)}")
        body = self._bodies["cars"][cars[key].number]
        name = name or f"{key}.x{x:+g}"
        return self.outputs.add(name, body.point(x))

    # ------------------------------------------------------------------ basic exports
    @property
    def C(self) -> np.ndarray:
        """Damping matrix (N s/m ...); the vertical model does not depend on speed."""
        return self.C0

    @property
    def n_inputs(self) -> int:
        """Number of wheelset inputs."""
        return len(self.input_names)

    def input_matrices(self):
        """Wheelset input matrices of eq. 3-13.

        Returns
        -------
        D, E : numpy.ndarray
            ``n x n_ws``: generalised forces per unit wheelset velocity (N s/m) and per unit
            wheelset displacement (N/m).
        """
        return self.D, self.E

    @property
    def state_labels(self) -> tuple[str, ...]:
        """State names of :meth:`state_space` (a track export): ``<q>``, then ``<q>_dot``, or
        ``<q>_dot_less_track`` for the trucks (``q' - M^-1 D u``,
        :func:`articss.models.track_input.track_state_names`)."""
        return tuple(track_state_names(self.dof_labels, self.mass_inverse() @ self.D))

    def track_inputs(self) -> TrackInputs:
        """The per-wheelset track inputs (:class:`articss.models.base.TrackInputs`).

        Returns
        -------
        TrackInputs
            Names ``wsK.z``, ``D``, ``E``, wheelset positions, single signal ``"z_track"``.
        """
        return TrackInputs(self.input_names, self.D, self.E, self.wheelset_positions)

    def delays(self, speed: float) -> np.ndarray:
        """Time delay of each wheelset behind the leading one.

        Parameters
        ----------
        speed : float
            Forward speed (m/s), > 0.

        Returns
        -------
        numpy.ndarray
            Delays (s), ``wheelset_positions / speed``; the leading wheelset has 0.
        """
        return self.wheelset_positions / check_speed(speed, "delays(speed)")

    # ------------------------------------------------------------------ state space
    def force_inputs(self) -> tuple[tuple[str, ...], np.ndarray]:
        """Vertical force actuators, one per truck carrying a joint (for suspension design).

        Actuator ``truckK.z_force`` (N) acts between joint K (the car-body ends resting on
        truck K) and the centre of truck K, pushing the joint up and the truck down: in
        parallel with the secondary suspension. Its generalised force is ``J^T u`` with
        ``J = e_jointK - e_truckK``.

        Returns
        -------
        names : tuple of str
            ``("truck1.z_force", ...)``.
        F : numpy.ndarray
            ``n_dof x n_actuators`` generalised-force matrix.
        """
        trucks = [t for t in self.consist.trucks if t.joint is not None]
        F = np.zeros((self.n_dof, len(trucks)))
        for k, t in enumerate(trucks):
            F[self.dof_index(f"joint{t.joint}.z"), k] = 1.0
            F[self.dof_index(f"{t.name}.z"), k] = -1.0
        return tuple(f"{t.name}.z_force" for t in trucks), F

    def state_space(self, speed: float | None = None, outputs: Sequence[str] | str | None = None,
                    *legacy, delay: str | None = None, order: int | None = None,
                    prefilter=None, forces: bool = False, band_hz: float | None = None):
        """Export the model as a named ``control.StateSpace``.

        The positional order is ``(speed, outputs)`` as :meth:`LateralModel.state_space
        <articss.models.lateral.LateralModel.state_space>`; the rest is keyword-only. The former
        order ``state_space(speed, delay, order, outputs, ...)`` is recognised (a delay
        value second, or more than two positional values) and keeps its meaning with a
        ``FutureWarning``. A speed given without ``delay`` is not silently dropped: the
        delay-free export does not depend on it, so a ``UserWarning`` says so (pass
        ``delay="none"`` to ask for it explicitly, or ``delay="pade"``).

        Parameters
        ----------
        speed : float, optional
            Forward speed (m/s), > 0; needed when ``delay="pade"``.
        outputs : str or sequence of str, optional
            Output names (see :attr:`output_names`); default all displacement outputs;
            ``"states"``: every state, named as the states.
        *legacy
            Deprecated positional ``delay, order, outputs, prefilter, forces`` (the former
            order, after ``speed``).
        delay : {None, "none", "pade"}
            ``None`` or ``"none"`` (default): the delay-free multi-input form, one input per
            wheelset (``wsK_z``, m, front to rear); drive it with each wheelset's own
            (delayed) track elevation. ``"pade"``: a single input ``"z_track"`` (m, at the
            leading wheelset); the delays are realised as a cascade of Padé blocks, one per
            gap between consecutive wheelsets (:func:`articss.models.delays.delay_cascade`).
        order : int, optional
            Padé order per gap (``delay="pade"`` only), >= 1; default from ``band_hz``, else
            :data:`articss.models.track_input.DEFAULT_PADE_ORDER`.
        prefilter : control.StateSpace, optional
            A strictly proper SISO (or named-output) system whose output ``"z_track"`` drives
            the consist, e.g. ``spectrum.shaping_filter(speed)``; its input becomes the input
            of the result. Because the prefilter output has no feedthrough, its derivative is
            available from its states, so truck accelerations become proper.
        forces : bool
            Append the force-actuator inputs of :meth:`force_inputs` (``truckK_z_force``, N)
            after the track input(s); accelerations see them directly (feedthrough).
        band_hz : float, optional
            Highest frequency (Hz) the Padé export must represent (``delay="pade"``):
            chooses the order, or warns (:class:`articss.models.track_input.PadeBandWarning`) if
            ``order`` does not cover it.

        Returns
        -------
        control.StateSpace
            States ``[prefilter], pade*, <q>``, then ``<q>_dot`` (the velocity, every
            coordinate but the trucks') or ``<q>_dot_less_track`` (``q' - M^-1 D u``, the
            trucks: :func:`articss.models.track_input.track_state_names`); named inputs and
            outputs; every name by :func:`articss.signals.signal_name` (``truck6_pitch``,
            ``car6_z_acc``). A Padé export is a
            :class:`articss.models.track_input.PadeStateSpace` carrying ``pade_band``
            (:class:`articss.models.track_input.PadeBand`).

        Raises
        ------
        ValueError
            Bad speed, delay, order or output name; ``order``/``band_hz`` without
            ``delay="pade"``; or an output (truck acceleration) that is improper for the
            requested input (use :meth:`frequency_response`, or a strictly proper
            ``prefilter``).

        See Also
        --------
        control.ss, articss.models.track_input.pade_order
        """
        if legacy or (isinstance(outputs, str) and outputs in ("none", "pade")):
            old = legacy_positional(
                "VerticalModel.state_space", (outputs, *legacy),
                ("delay", "order", "outputs", "prefilter", "forces"),
                {"delay": delay, "order": order, "prefilter": prefilter},
                "call state_space(speed, outputs, delay=..., order=...)")
            delay, outputs = old.get("delay"), old.get("outputs")
            order = old.get("order", order)
            prefilter = old.get("prefilter", prefilter)
            forces = old.get("forces", forces)
        if delay not in (None, "none", "pade"):
            raise ValueError(f"delay must be None, 'none' or 'pade', got {delay!r}")
        if delay is None and speed is not None:
            warnings.warn("VerticalModel.state_space: speed given without delay; the "
                          "delay-free per-wheelset export (inputs wsK_z) is returned and does "
                          "not depend on speed. Pass delay='pade' for the single-input plant "
                          "with Padé delays at this speed, or delay='none' to ask for the "
                          "delay-free one", UserWarning, stacklevel=2)
        if speed is not None:
            check_speed(speed, "state_space(speed)")
        return track_state_space(self, speed, "pade" if delay == "pade" else "none", order,
                                 outputs, prefilter, forces, band_hz=band_hz)

    # ------------------------------------------------------------------ frequency domain
    def receptance(self, frequencies_hz) -> np.ndarray:
        """Delay-free responses of the coordinates to each wheelset displacement.

        Parameters
        ----------
        frequencies_hz : array_like
            Frequencies (Hz), >= 0.

        Returns
        -------
        numpy.ndarray
            Complex ``(n_dof, n_ws, nf)``: ``(K - w^2 M + j w C)^-1 (j w D + E)``.
        """
        w = 2 * np.pi * check_frequencies(frequencies_hz, "frequencies_hz")
        return batched_solve(self.M, self.C0, self.K, w,
                             lambda _sl, ww: (1j * ww[:, None, None] * self.D[None]
                                              + self.E[None]))

    # ------------------------------------------------------------------ modes
    def modes(self, include_overdamped: bool = False):
        """Deprecated (``FutureWarning``): call :func:`articss.modes` ``(model)``.

        The same table: the vertical model does not depend on speed, so ``articss.modes``
        needs no speed for it.

        Parameters
        ----------
        include_overdamped : bool
            Also list the real (overdamped) eigenvalues (damping ratio 1, frequency
            ``|lambda|/(2 pi)``).

        Returns
        -------
        articss.stability.modal.ModalResult
            Least damped first; each shape normalised so its largest element is ``1 ∠ 0``.
        """
        modes = deprecated_method("VerticalModel.modes()", "articss.stability.modal:modes",
                                  "articss.modes(model)")
        return modes(self, include_overdamped=include_overdamped)


def vertical_model(consist: Consist, options: VerticalOptions | None = None, *,
                   extra_points: Mapping[str, tuple[int, float]] | None = None,
                   **kw) -> VerticalModel:
    """Assemble the vertical forced-response model of a consist.

    Parameters
    ----------
    consist : Consist
        From :func:`articss.articulated` or :func:`articss.mixed`.
    options : VerticalOptions, optional
        Modelling choices; keyword arguments (``primary=``, ``secondary_per_end=``,
        ``secondary_lever=``, ``end_truck=``) are a shortcut.
    extra_points : mapping, optional
        ``{"name": (car, x_from_cg)}``: extra named outputs at points of car bodies (car
        number or name, distance ahead of the cg in m), see :meth:`VerticalModel.point_output`.
    **kw
        Fields of :class:`VerticalOptions`.

    Returns
    -------
    VerticalModel

    Examples
    --------
    >>> import articss
    >>> from articss.models.vertical import vertical_model
    >>> vertical_model(articss.articulated(10)).n_dof
    33
    """
    if options is not None and kw:
        raise TypeError("give either options= or keyword options, not both")
    if options is None:
        options = VerticalOptions(**kw)
    if not isinstance(consist, Consist):
        raise TypeError(f"vertical_model needs a Consist, got {type(consist).__name__}")
    if any(t.values.get("k_series_pz", 0.0) > 0 for t in consist.trucks):
        import warnings

        from ..checks import user_stacklevel

        # not silent: only the lateral model has the series element (models.series_dampers)
        warnings.warn("k_series_pz > 0: the vertical model has pure primary dampers (the "
                      "series stiffness is articss.models.series_dampers', lateral only)",
                      UserWarning, stacklevel=user_stacklevel())
    return VerticalModel(consist, options, extra_points)


__getattr__ = moved_names(__name__, {
    "Mode": "articss.stability.modal:Mode",
    "ModalTable": "articss.stability.modal:ModalResult",
    "Dropout": "articss.ride.dropouts:Dropout",
    "dropout_frequencies": "articss.ride.dropouts:dropout_frequencies",
    "find_dropouts": "articss.ride.dropouts:find_dropouts",
    "detected_dropouts": "articss.ride.dropouts:detected_dropouts",
})
