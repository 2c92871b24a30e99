"""Named physical outputs of the lateral model (car-body floor, wheelsets, suspensions).

Every coordinate is an output already (``truck3.y`` ...; with ``_vel`` in m/s or rad/s and
``_acc`` in m/s² or rad/s², exact from the equations of motion). :func:`make_outputs` adds:

==============================  ====  ===================================================
name                            unit  meaning
==============================  ====  ===================================================
``carK.y``, ``carK.yaw``        m,    lateral displacement of the cg and yaw of an
                                rad   articulated car body (conventional bodies have the
                                      coordinates ``convK.y``, ``convK.yaw``)
``carK.floor_y``                m     floor lateral displacement above the cg: the body's
                                      lateral motion plus the roll contribution at
                                      ``h_floor`` (floor height above the model's cg, which
                                      is the joint level ``r0 + h4 + h3``; negative below)
``carK.floor_front_y``,         m     floor lateral displacement above the front / rear
``carK.floor_rear_y``                 truck centre (``s_f`` ahead, ``s_r`` behind the cg)
``truckK.wsJ.y_rel``            m     wheelset lateral displacement relative to the track
                                      under it, ``y_w - y_t`` (sees the track input)
``truckK.wsJ.creep_y``          N     lateral creep force on the wheelset (both wheels),
                                      ``-2 f11 xi_y - 2 f12 xi_sp``, +y left
``truckK.wsJ.rail_y``           N     total lateral wheel-rail force on the wheelset: creep
                                      plus the lateral resultant of the normal forces
``truckK.lateral_stroke``       m     deflection of the truck's secondary lateral element
                                      (joint-to-truck, or car-to-truck on conventional and
                                      end trucks): truck point ``h3`` above its cg minus the
                                      joint (car point) above it
``truckK.lateral_force``        N     force of that element (spring + damper) on the joint
                                      or car body, +y left; ``jointK.lateral_force`` is the
                                      same force at the joint over truck K
``truckK.lateral_damper_force`` N     its damper part, ``c_sy`` times the stroke rate
``truckK.yaw_front``,           rad   yaw of the car ahead of (behind) truck K relative to
``truckK.yaw_rear``                   the truck: the car-to-truck yaw damper's stroke angle
``truckK.yaw_front_damper``,    N m   moment of that yaw damper on the truck, ``c`` times
``truckK.yaw_rear_damper``            the stroke-angle rate (the actuator torque excluded)
==============================  ====  ===================================================

Heights. The model's car body has its lateral coordinate, its roll axis and its cg at the
level where the joints and lateral connections act on it (the report's equations give it no
roll lever there): the joint level, ``r0 + h4 + h3`` = 1.18 m above rail in the baseline.
``h_floor`` is measured from that level (baseline -0.03 m: the floor 1.15 m above rail), a
geometric lever whatever a real car's cg height (1.4-1.8 m; ``docs/modelling.md``,
"Heights", shows that a floor 0.45-0.63 m below the body reference changes the floor RMS by
less than 1.3 %).

Displacement outputs have ``_vel`` and ``_acc`` derivatives; the force outputs do not.
Accelerations of outputs that see the track velocity directly (wheelset accelerations, the
``y_rel`` acceleration) are improper for displacement track inputs; see
:func:`articss.models.track_input.track_state_space`.
"""

from __future__ import annotations

from .assembly import combine

__all__ = ["make_outputs"]


def _split(row: dict, n: int) -> tuple[dict, dict]:
    """Coordinate part and track-input part (column index) of a row."""
    q = {i: c for i, c in row.items() if i < n}
    t = {i - n: c for i, c in row.items() if i >= n}
    return q, t


def _floor_height(model, car) -> float:
    return float(car.values.get("h_floor", model.consist.params["h_floor"]))


def make_outputs(model, progress=None) -> None:
    """Add the named physical outputs of a :class:`articss.models.lateral.LateralModel`.

    Parameters
    ----------
    model : LateralModel
        Assembled model (its bodies and suspension rows are read).
    progress : callable, optional
        Called with the fraction of the outputs made (0..1), ~20 times (a third of a long
        model's build).

    Returns
    -------
    None
    """
    out = model.outputs
    n = model.n_dof
    parts = model.body_rows()
    cars, wheelsets = parts["cars"], parts["wheelsets"]
    for car in model.consist.cars:
        cb = cars[car.number]
        if car.kind == "articulated":
            out.add(f"{car.name}.y", cb.y, unit="m")
            out.add(f"{car.name}.yaw", cb.yaw, unit="rad")
        h = _floor_height(model, car)
        # A point h above the cg moves by y - h*roll (the body's "h below" is -h).
        out.add(f"{car.name}.floor_y", cb.point(0.0, -h), unit="m")
        out.add(f"{car.name}.floor_front_y", cb.point(car.s_f, -h), unit="m")
        out.add(f"{car.name}.floor_rear_y", cb.point(-car.s_r, -h), unit="m")
    trucks = model.consist.trucks
    every = max(1, len(trucks) // 20)
    for i, t in enumerate(trucks):
        if progress is not None and i % every == 0:
            progress(i / len(trucks))
        v = t.values
        for k in (1, 2):
            wb = wheelsets[(t.number, k)]
            q, tr = _split(wb.rel, n)
            out.add(f"{t.name}.ws{k}.y_rel", q, track=tr, unit="m")
            f11, f12 = v["f11"], v["f12"]
            a, r0, dlt, w = v["a"], v["r0"], v["delta"], v["w_app"]
            contact = combine((1.0, wb.y), (r0, wb.roll))
            normal = combine((dlt / a, wb.rel), (1.0, wb.roll))
            # F = -2 f11 (contact'/V - yaw) - 2 f12 (yaw'/V - delta rel/(a r0))
            disp = combine((2 * f11, wb.yaw), (2 * f12 * dlt / (a * r0), wb.rel))
            vel = combine((-2 * f11, contact), (-2 * f12, wb.yaw))
            for name, d in (("creep_y", disp), ("rail_y", combine((1.0, disp), (-w, normal)))):
                q0, t0 = _split(d, n)
                q1, t1 = _split(vel, n)
                out.add_combination(f"{t.name}.ws{k}.{name}", q0, q1, t0, t1, speed_power=-1,
                                    unit="N")
        rec = model.suspension_rows().get(t.number)
        if rec is None:  # pragma: no cover - every truck has a secondary connection
            continue
        lat, k_y, c_y = rec["lateral"]
        out.add(f"{t.name}.lateral_stroke", lat, unit="m")
        out.add_combination(f"{t.name}.lateral_force", {i: k_y * c for i, c in lat.items()},
                            {i: c_y * c for i, c in lat.items()}, unit="N")
        if t.joint is not None:
            out.add_combination(f"joint{t.joint}.lateral_force",
                                {i: k_y * c for i, c in lat.items()},
                                {i: c_y * c for i, c in lat.items()}, unit="N")
        out.add_combination(f"{t.name}.lateral_damper_force", None,
                            {i: c_y * c for i, c in lat.items()}, unit="N")
        for side, yaw, _k, c in rec["yaw"]:
            out.add(f"{t.name}.yaw_{side}", yaw, unit="rad")
            out.add_combination(f"{t.name}.yaw_{side}_damper", None,
                                {i: c * x for i, x in yaw.items()}, unit="N m")
