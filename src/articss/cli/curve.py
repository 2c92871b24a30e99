"""Steady-curving command of the CLI: ``articss curve`` (:mod:`articss.curving`).

``articss curve --radius-m 2000 --cant-deficiency-mm 100 --json``, or with
``--speed-kmh V --cant-mm C`` instead of the cant deficiency. JSON keys are a contract:
``radius_m``, ``wheelsets`` (``name``, ``y_rel_mm``, ``attack_mrad``, ``flange_contact``,
``wear_number_n``, ``lateral_force_kn``, ``axle_load_kn`` (the wheelset's own truck's
``2 w_app``, per-element overrides included), ...), ``min_radius_no_flange_m``; more keys may be
added. Flange contact (the linear result is invalid) shows in every output format.
"""

from __future__ import annotations

from .common import (
    DENSE_MAX_CARS,
    UsageError,
    add_common_options,
    emit,
    float_arg,
    point_from_args,
    speed_arg,
)

__all__ = ["register", "cmd_curve", "radius_arg"]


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
    model = point_from_args(args).model()
    consist = model.consist
    basis = curving_basis(model)
    kw = ({"cant_deficiency_m": args.cant_deficiency_mm * 1e-3} if pair_hd else
          {"speed": args.speed_kmh * KMH, "cant_m": args.cant_mm * 1e-3})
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
        "radius_m": res.radius_m, "direction": res.direction,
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
    p.set_defaults(func=cmd_curve)
