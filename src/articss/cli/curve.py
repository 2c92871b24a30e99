"""Steady-curving command of the CLI: ``articss curve`` (:mod:`articss.curving`).

``articss curve --radius-m 2000 --cant-deficiency-mm 100 --json``, or with
``--speed-kmh V --cant-mm C`` instead of the cant deficiency. JSON keys are a contract:
``radius_m``, ``wheelsets`` (``name``, ``y_rel_mm``, ``attack_mrad``, ``flange_contact``,
``wear_number_n``, ``lateral_force_kn``, ``axle_load_kn`` (the static axle load of the
wheelset's truck counted from the masses, :func:`articss.contact.static_loads`, per-element
overrides included), ...), ``min_radius_no_flange_m``, ``model`` (``"linear"``); more keys may
be added. Flange contact (the linear result is invalid) shows in every output format.

``--contact S1002/60E1/40`` curves on the contact table instead
(:func:`articss.curving.curve_contact`): the same keys, ``model`` ``"contact"``, and per
wheelset ``y_over_q`` (left, right) with ``nadal_limit`` beside it, ``two_point``,
``creep_saturated`` and ``wheels`` (each wheel's Y, Q, Y/Q, Nadal, flange and tread forces).
Flange contact is then a result (two-point contact), not an invalidity. A curve without
equilibrium prints its reason (``equilibrium: false``, no wheelsets) and exits with 1.
"""

from __future__ import annotations

from .common import (
    CREEP_LAWS,
    DENSE_MAX_CARS,
    UsageError,
    add_common_options,
    emit,
    float_arg,
    point_and_contact_from_args,
    speed_arg,
)

__all__ = ["register", "cmd_curve", "radius_arg", "contact_arg"]


def contact_arg(text: str):
    """The ``--contact`` argument: a wheel-rail pair, checked as
    :func:`articss.contact.parse_contact` checks it (one line naming what is wrong).

    Parameters
    ----------
    text : str
        ``"S1002/60E1/40"`` or ``"wheel-file,rail-file,40"``.

    Returns
    -------
    ContactSpec
    """
    import argparse

    from ..contact.spec import parse_contact

    try:
        return parse_contact(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


#: Argument type of ``--radius-m``: a finite number > 0 (m); the curving module's own lower
#: limit (``MIN_RADIUS_M``) is checked when the curve is solved.
radius_arg = float_arg(0.0, None, lo_open=True, unit="m")

# Cant and cant deficiency (mm): any finite number here, their ranges are the curving module's.
_mm = float_arg(unit="mm")


def cmd_curve(args) -> None:
    """``articss curve``: steady curving per wheelset, and the flange-contact radius.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``curve`` subcommand.
    """
    from ..checks import KMH
    from ..curving.steady import curve, curving_basis, min_radius_no_flange

    pair_hd = args.cant_deficiency_mm is not None
    pair_v = args.speed_kmh is not None or args.cant_mm is not None
    if pair_hd and pair_v:
        raise UsageError("give either --cant-deficiency-mm or --speed-kmh with --cant-mm, "
                         "not both")
    if not pair_hd and not (args.speed_kmh is not None and args.cant_mm is not None):
        raise UsageError("give --cant-deficiency-mm, or --speed-kmh together with --cant-mm")
    # --contact curves on the contact table itself (curve_contact replaces the wheel-rail
    # element), so the model is not linearised at an amplitude
    model = point_and_contact_from_args(args, contact=False)[0].model()
    consist = model.consist
    kw = ({"cant_deficiency_m": args.cant_deficiency_mm * 1e-3} if pair_hd else
          {"speed": args.speed_kmh * KMH, "cant_m": args.cant_mm * 1e-3})
    if args.contact is not None:
        return _curve_contact(args, model, kw)
    if args.law is not None or args.mu is not None:
        raise UsageError("--law and --mu need --contact (the linear curving has linear creep)")
    basis = curving_basis(model)
    res = curve(model, args.radius_m, direction=args.direction, basis=basis, **kw)
    lim = min_radius_no_flange(model, direction=args.direction, basis=basis, **kw)
    wheelsets = []
    for w in res.wheelsets:
        wheelsets.append({
            "name": w.name, "y_rel_mm": 1e3 * w.y_rel, "y_outward_mm": 1e3 * w.y_outward,
            "attack_mrad": 1e3 * w.attack_angle, "flange_contact": w.flange_contact,
            "wear_number_n": w.wear_number, "lateral_force_kn": 1e-3 * w.rail_lateral,
            "creep_lateral_kn": 1e-3 * w.creep_lateral,
            "creep_longitudinal_kn": [1e-3 * f for f in w.force_long],
            "sigma_y_kn": 1e-3 * w.track_shift_force, "axle_load_kn": 1e-3 * w.axle_load,
            "prudhomme_limit_kn": 1e-3 * w.prudhomme_limit, "prudhomme_ok": w.prudhomme_ok,
            "creep_load_ratio": w.creep_load_ratio})
    obj = {
        "model": "linear", "radius_m": res.radius_m, "direction": res.direction,
        "speed_kmh": None if res.speed is None else res.speed / KMH,
        "cant_mm": None if res.cant_m is None else 1e3 * res.cant_m,
        "cant_deficiency_mm": 1e3 * res.cant_deficiency_m,
        "unbalanced_acceleration_m_s2": res.accel,
        "flange_clearance_mm": 1e3 * res.flange_clearance,
        "linear_valid": res.linear_valid, "flange_contact": res.flange_contact,
        "wheelsets": wheelsets,
        # suspension, inter-car and coupler elements (deflection in its unit, SI; force N or
        # N m; dampers carry none in steady state) and body poses relative to the track
        "elements": [e.to_dict() for e in res.elements],
        "min_radius_no_flange_m": lim.radius_m,
        "min_radius_wheelset": lim.wheelset,
        "min_radius_cant_deficiency_mm": (None if lim.cant_deficiency_m is None
                                          else 1e3 * lim.cant_deficiency_m),
        "notes": list(res.notes),
        "consist": consist.describe(),
    }
    speed = "" if res.speed is None else f", {res.speed / KMH:g} km/h, cant " \
                                          f"{1e3 * res.cant_m:g} mm"
    lines = [f"steady curving, {consist.describe()}: R = {res.radius_m:g} m "
             f"({res.direction}), cant deficiency {1e3 * res.cant_deficiency_m:.1f} mm{speed}"]
    if res.flange_contact:
        n_bad = sum(w.flange_contact for w in res.wheelsets)
        lines.append(f"FLANGE CONTACT at {n_bad} wheelset(s) (|y_rel| > "
                     f"{1e3 * res.flange_clearance:g} mm): the linear result is INVALID")
    lines.append(f"{'wheelset':>12} {'y_rel mm':>9} {'attack mrad':>11} {'wear N':>8} "
                 f"{'Y kN':>7} {'SigmaY kN':>9} {'limit kN':>8}  flange")
    for w in res.wheelsets:
        lines.append(f"{w.name:>12} {1e3 * w.y_rel:9.3f} {1e3 * w.attack_angle:11.3f} "
                     f"{w.wear_number:8.2f} {1e-3 * w.rail_lateral:7.2f} "
                     f"{1e-3 * w.track_shift_force:9.2f} {1e-3 * w.prudhomme_limit:8.1f}  "
                     f"{'CONTACT' if w.flange_contact else 'no'}")
    if lim.radius_m is None:
        lines.append("min radius without flange contact: none (every radius has contact)")
    else:
        lines.append(f"min radius without flange contact: {lim.radius_m:.0f} m "
                     f"(first {lim.wheelset}, cant deficiency "
                     f"{1e3 * lim.cant_deficiency_m:.1f} mm)")
    lines.append("  y_rel +y left; attack positive toward the outer rail; Y: lateral "
                 "wheel-rail force on the wheelset; SigmaY: on the track (Prud'homme "
                 "10 + P/3 kN)")
    emit(args, obj, "\n".join(lines))


def _contact_wheelset(w) -> dict:
    """One wheelset of a contact curving, in the CLI's units (mm, mrad, kN)."""
    from ..curving.results import Y_OVER_Q_LIMIT

    wheels = [{
        "side": x.side, "outer": x.outer, "y_kn": 1e-3 * x.y_force, "q_kn": 1e-3 * x.q_force,
        "y_over_q": x.y_over_q, "nadal_limit": x.nadal_limit, "nadal_ok": x.nadal_ok,
        "y_over_q_limit": Y_OVER_Q_LIMIT, "y_over_q_ok": x.y_over_q_ok,
        "flange_contact": x.flange_contact, "two_point": x.two_point,
        "tread_normal_kn": 1e-3 * x.tread_normal, "flange_normal_kn": 1e-3 * x.flange_normal,
        "contact_angle_deg": x.contact_angle_deg, "rolling_radius_mm": 1e3 * x.rolling_radius,
        "saturation": x.saturation, "creep_saturated": x.saturated} for x in w.wheels]
    return {
        "name": w.name, "y_rel_mm": 1e3 * w.y_rel, "y_outward_mm": 1e3 * w.y_outward,
        "attack_mrad": 1e3 * w.attack_angle, "flange_contact": w.flange_contact,
        "two_point": w.two_point, "wear_number_n": w.wear_number,
        "lateral_force_kn": 1e-3 * w.rail_lateral, "creep_lateral_kn": 1e-3 * w.creep_lateral,
        "creep_longitudinal_kn": [1e-3 * f for f in w.force_long],
        "sigma_y_kn": 1e-3 * w.track_shift_force, "axle_load_kn": 1e-3 * w.axle_load,
        "prudhomme_limit_kn": 1e-3 * w.prudhomme_limit, "prudhomme_ok": w.prudhomme_ok,
        "creep_load_ratio": w.creep_load_ratio, "creep_saturated": w.creep_saturated,
        "y_over_q": list(w.y_over_q), "nadal_limit": [x.nadal_limit for x in w.wheels],
        "nadal_ok": w.nadal_ok, "y_over_q_limit": Y_OVER_Q_LIMIT, "wheels": wheels}


def _curve_contact(args, model, kw) -> int:
    """``articss curve --contact``: curving on the contact table (exit 1 without
    equilibrium)."""
    from ..checks import KMH
    from ..curving.contact import contact_setup, curve_contact, min_radius_no_flange_contact
    from ..curving.results import Y_OVER_Q_LIMIT

    setup = contact_setup(model, args.contact, law=args.law or "polach", mu=args.mu)
    res = curve_contact(None, args.radius_m, setup=setup, direction=args.direction, **kw)
    hd = res.cant_deficiency_m
    lim = min_radius_no_flange_contact(setup, cant_deficiency_m=hd, direction=args.direction,
                                       known=res)
    consist = model.consist
    onset = [None if o is None else 1e3 * o for o in res.flange_onset_m]
    obj = {
        "model": "contact", "contact": res.contact, "law": res.law, "mu": res.mu,
        "radius_m": res.radius_m, "direction": res.direction,
        "speed_kmh": None if res.speed is None else res.speed / KMH,
        "cant_mm": None if res.cant_m is None else 1e3 * res.cant_m,
        "cant_deficiency_mm": 1e3 * hd, "unbalanced_acceleration_m_s2": res.accel,
        "equilibrium": res.equilibrium, "reason": res.reason,
        "flange_onset_mm": onset, "flange_contact": res.flange_contact,
        "creep_saturated": res.creep_saturated,
        "max_y_over_q": res.max_y_over_q if res.equilibrium else None,
        "max_sigma_y_ratio": res.max_shift_ratio if res.equilibrium else None,
        "y_over_q_limit": Y_OVER_Q_LIMIT,
        "wheelsets": [_contact_wheelset(w) for w in res.wheelsets],
        "elements": [e.to_dict() for e in res.elements],
        "min_radius_no_flange_m": lim.radius_m, "min_radius_wheelset": lim.wheelset,
        "min_radius_cant_deficiency_mm": 1e3 * hd,
        "iterations": res.iterations, "continuation_steps": res.continuation_steps,
        "notes": list(res.notes), "consist": consist.describe(),
    }
    speed = "" if res.speed is None else f", {res.speed / KMH:g} km/h, cant " \
                                          f"{1e3 * res.cant_m:g} mm"
    lines = [f"steady curving on {res.contact} ({res.law}, mu = {res.mu:g}), "
             f"{consist.describe()}: R = {res.radius_m:g} m ({res.direction}), cant "
             f"deficiency {1e3 * hd:.1f} mm{speed}"]
    if not res.equilibrium:
        lines.append(f"NO EQUILIBRIUM: {res.reason}")
        emit(args, obj, "\n".join(lines))
        return 1
    if res.flange_contact:
        n_fl = sum(w.flange_contact for w in res.wheelsets)
        lines.append(f"FLANGE CONTACT (two-point) at {n_fl} wheelset(s): a result, Y/Q "
                     "against Nadal below")
    lines.append(f"{'wheelset':>12} {'y_rel mm':>9} {'attack mrad':>11} {'wear N':>8} "
                 f"{'Y/Q out':>7} {'Nadal':>5} {'Y/Q in':>6} {'SigmaY kN':>9} {'limit kN':>8}"
                 "  flags")
    for w in res.wheelsets:
        out = next(x for x in w.wheels if x.outer)
        inn = next(x for x in w.wheels if not x.outer)
        flags = [f for f, on in (("FLANGE 2-PT", w.flange_contact),
                                 ("2-PT", w.two_point and not w.flange_contact),
                                 ("Y/Q>NADAL", not w.nadal_ok),
                                 ("Y/Q>0.8", max(w.y_over_q) > Y_OVER_Q_LIMIT),
                                 ("SIGMAY>PRUDHOMME", not w.prudhomme_ok),
                                 ("SATURATED", w.creep_saturated)) if on]
        lines.append(f"{w.name:>12} {1e3 * w.y_rel:9.3f} {1e3 * w.attack_angle:11.3f} "
                     f"{w.wear_number:8.2f} {out.y_over_q:7.3f} {out.nadal_limit:5.2f} "
                     f"{inn.y_over_q:6.3f} {1e-3 * w.track_shift_force:9.2f} "
                     f"{1e-3 * w.prudhomme_limit:8.1f}  {' '.join(flags) or '-'}")
    if lim.radius_m is None:
        lines.append("min radius without flange contact: none (every radius has contact)")
    elif lim.wheelset is None:
        lines.append(f"min radius without flange contact: below {lim.radius_m:g} m")
    else:
        lines.append(f"min radius without flange contact: {lim.radius_m:.0f} m (first "
                     f"{lim.wheelset}, cant deficiency {1e3 * hd:.1f} mm)")
    nadal = min(x.nadal_limit for w in res.wheelsets for x in w.wheels)
    lines.append(f"  largest Y/Q {res.max_y_over_q:.3f} (Nadal {nadal:.2f} for the flange "
                 "angle and mu; "
                 f"EN 14363 {Y_OVER_Q_LIMIT:g}); largest |SigmaY| / Prud'homme "
                 f"{res.max_shift_ratio:.3f} (10 + P/3 kN, P the static axle load)")
    lines.append("  y_rel +y left; attack positive toward the outer rail; Y/Q per wheel, Y "
                 "toward the rail's field side; SigmaY: the axle's force on the track")
    emit(args, obj, "\n".join(lines))
    return 0


def register(subparsers) -> None:
    """Add the ``curve`` subcommand.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("curve", help="steady-state linear curving per wheelset "
                              "(offsets, attack angles, wear, forces, flange contact)")
    # The track-input matrices of the lateral model are dense (n x 4 n_trucks): 200 cars
    # take 0.5 s, 1000 cars 20 s and ~1 GB.
    add_common_options(p, max_cars=DENSE_MAX_CARS)
    p.add_argument("--radius-m", type=radius_arg, required=True, metavar="M",
                   help="curve radius, m, >= 50")
    p.add_argument("--cant-deficiency-mm", type=_mm, metavar="MM",
                   help="cant deficiency, mm, |value| <= 300 (negative: cant excess)")
    p.add_argument("--speed-kmh", type=speed_arg, metavar="KMH",
                   help="speed, km/h (with --cant-mm, instead of --cant-deficiency-mm)")
    p.add_argument("--cant-mm", type=_mm, metavar="MM", help="cant, mm, 0..200 (with "
                   "--speed-kmh)")
    p.add_argument("--direction", default="left", choices=["left", "right"],
                   help="curve direction (+y is left)")
    p.add_argument("--contact", type=contact_arg, metavar="WHEEL/RAIL/INCL",
                   help="curve on the contact table of this wheel-rail pair (S1002/60E1/40; "
                        "files: 'my.whl,my.ban,40'): nonlinear geometry, creep and two-point "
                        "flange contact, Y/Q against Nadal")
    p.add_argument("--law", "--creep-law", dest="law", choices=CREEP_LAWS,
                   help="creep-force law with --contact (default polach)")
    p.add_argument("--mu", type=float_arg(0.0, 1.0, lo_open=True), metavar="MU",
                   help="friction coefficient with --contact, (0, 1] (default 0.3)")
    p.set_defaults(func=cmd_curve)
