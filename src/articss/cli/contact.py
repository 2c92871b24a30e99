"""Wheel-rail contact commands of the CLI: ``articss contact`` and ``articss hunting``.

``articss contact --wheel S1002 --rail 60E1 --inclination 40 --gauge-mm 1435 --json``: the
contact geometry of a pair (equivalent conicity against amplitude, flange contact, jumps),
the Hertz ellipses and Kalker's creep coefficients at the static wheel loads of the consist
(or ``--wheel-load-kn``), and the linearised parameters at ``--amplitude-mm``. JSON keys
(a contract): ``equivalent_conicity`` (``amplitude_mm``, ``tan_gamma_e``), ``conicity_3mm``,
``flange_contact_mm``, ``jumps_mm``, ``hertz``, ``creep_coefficients``; more may be added.

``articss hunting --contact S1002/60E1/40 --json``: quasi-linear hunting, the critical speed
against the amplitude (:func:`articss.studies.hunting.quasi_linear_hunting`). JSON keys (a
contract): ``amplitude_mm``, ``tan_gamma_e``, ``critical_speed_kmh`` (null where stable),
``lowest_critical_speed_kmh`` and the flags (``bifurcation``, ``unstable_at_vmin``,
``stable_throughout``, ``lowest_is_upper_bound``).

Bad profiles, unknown names, profiles that never touch and amplitudes beyond flange contact
are one-line errors (exit 2).
"""

from __future__ import annotations

import math
import os

from .common import (
    CONICITY_METHODS,
    DENSE_MAX_CARS,
    UsageError,
    add_common_options,
    add_contact_options,
    add_gyroscopic_option,
    add_speed_range,
    check_speed_range,
    emit,
    float_arg,
    int_arg,
    jobs_arg,
    point_and_contact_from_args,
    point_from_args,
    progress_printer,
)

__all__ = ["register", "cmd_contact", "cmd_hunting", "amplitudes_arg", "CONTACT_KEYS",
           "REPORT_CREEP"]

#: Leading keys of ``articss contact --json``, in order (more follow).
CONTACT_KEYS = ("equivalent_conicity", "conicity_3mm", "flange_contact_mm", "jumps_mm",
                "hertz", "creep_coefficients")

#: The report's Table 2-2 creep coefficients per wheel, shown beside the contact's.
REPORT_CREEP = {"f11_n": 6.55e6, "f12_nm": 2.396e4, "f22_nm2": 0.0, "f33_n": 8.15e6}


def amplitudes_arg(text: str) -> list[float]:
    """Argument type of a comma-separated list of amplitudes, mm (1 to 200, each in (0, 30]).

    Parameters
    ----------
    text : str
        Command-line text, e.g. ``"0.5,1,2,3"``.

    Returns
    -------
    list of float

    Raises
    ------
    argparse.ArgumentTypeError
        Not numbers, out of range, none or too many.
    """
    import argparse

    out = []
    for tok in text.split(","):
        tok = tok.strip()
        if not tok:
            continue
        try:
            v = float(tok)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{tok!r} is not a number (give amplitudes in mm "
                                             "separated by commas, e.g. 0.5,1,2,3)") from None
        if not math.isfinite(v) or not 0 < v <= 30:
            raise argparse.ArgumentTypeError(f"amplitude {tok} mm is not in (0, 30]")
        out.append(v)
    if not out or len(out) > 200:
        raise argparse.ArgumentTypeError(f"give 1 to 200 amplitudes, got {len(out)}")
    return out


def _spec(args):
    """The pair of ``--wheel``, ``--rail``, ``--inclination`` and the track options."""
    from ..contact.spec import parse_contact

    fields = (args.wheel, args.rail, str(args.inclination))
    sep = "," if any(os.sep in f or "." in f for f in fields[:2]) else "/"
    kw = {k: float(v) for k, v in (("gauge_mm", args.gauge_mm),
                                   ("wheel_radius_mm", args.wheel_radius_mm),
                                   ("flange_back_mm", args.flange_back_mm)) if v is not None}
    return parse_contact(sep.join(fields), **kw)


def _load_groups(args):
    """Distinct static wheel loads and the trucks carrying each (or ``--wheel-load-kn``)."""
    from ..contact.loads import static_loads

    if args.wheel_load_kn is not None:
        return [(1e3 * args.wheel_load_kn, None)], None
    point = point_from_args(args)
    loads = static_loads(point.consist())
    groups: dict = {}
    for name, q in zip(loads.trucks, loads.wheel_load_n, strict=True):
        groups.setdefault(float(f"{q:.9g}"), (float(q), []))[1].append(name)
    return sorted(groups.values()), point


def cmd_contact(args) -> None:
    """``articss contact``: geometry, conicity, Hertz and creep coefficients of a pair.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``contact`` subcommand.
    """
    import numpy as np

    from ..contact.conicity import equivalent_conicity
    from ..contact.hertz import hertz_contact
    from ..contact.linearise import linearise, max_amplitude_mm, mean_creep_coefficients

    spec = _spec(args)
    table = spec.table()
    method = args.method
    top = max_amplitude_mm(table, method)
    amps = args.amplitudes_mm
    if amps is None:
        amps = [a for a in np.round(np.arange(0.5, top + 1e-9, 0.1), 3)] or [min(0.5, top)]
    cone = equivalent_conicity(table, amps, method=method)
    c3 = None
    notes = list(table.notes) + list(cone.notes)
    if top >= 3.0:
        c3 = float(equivalent_conicity(table, [3.0], method=method).tan_gamma_e[0])
    else:
        notes.append(f"3 mm is beyond flange contact (largest amplitude {top:g} mm): no "
                     "conicity_3mm")
    groups, point = _load_groups(args)
    nu, G = 0.28, 8.1e10
    k0 = int(np.argmin(np.abs(table.y_mm)))
    hz = {"y_mm": float(table.y_mm[k0]), "side": "left", "wheel_load_n": [], "trucks": [],
          "a_mm": [], "b_mm": [], "a_over_b": [], "p0_pa": [], "approach_mm": [],
          "normal_force_n": [], "valid": [], "young_pa": 2 * G * (1 + nu), "poisson": nu}
    for q, trucks in groups:
        h = hertz_contact(table, q, young_pa=2 * G * (1 + nu), poisson=nu)
        hz["wheel_load_n"].append(q)
        hz["trucks"].append(trucks)
        for key in ("a_mm", "b_mm", "a_over_b", "p0_pa", "approach_mm", "normal_force_n"):
            v = float(np.asarray(getattr(h, key))[k0])
            hz[key].append(v if math.isfinite(v) else None)
        hz["valid"].append(bool(np.asarray(h.valid)[k0]))
    A = args.amplitude_mm
    if A is None:
        A = min(3.0, top)
        if A < 3.0:
            notes.append(f"linearised and creep coefficients at {A:g} mm, the largest amplitude "
                         "on the tread (3 mm reaches flange contact)")
    if point is not None:
        lin = linearise(spec, point, amplitude_mm=A, method=method)
        by = {t: i for i, t in enumerate(lin.trucks)}
        rows = [by[trucks[0]] for _, trucks in groups]
        creep = {"amplitude_mm": A, "wheel_load_n": [float(lin.wheel_load_n[i]) for i in rows],
                 "trucks": [trucks for _, trucks in groups],
                 **{k: [float(getattr(lin, k)[i]) for i in rows]
                    for k in ("f11_n", "f12_nm", "f22_nm2", "f33_n")}}
    else:
        lin = linearise(spec, amplitude_mm=A, method=method, creep=False, loads=False)
        q = groups[0][0]
        mean = mean_creep_coefficients(spec, q, A, method=method, poisson=nu,
                                       shear_modulus_pa=G)
        creep = {"amplitude_mm": A, "wheel_load_n": [q], "trucks": [None],
                 **{k: [mean[k]] for k in ("f11_n", "f12_nm", "f22_nm2", "f33_n")}}
    creep.update({"poisson": nu, "shear_modulus_pa": G, "report_table_2_2": REPORT_CREEP})
    obj = {
        "equivalent_conicity": {"amplitude_mm": [float(a) for a in cone.amplitude_mm],
                                "tan_gamma_e": [float(t) for t in cone.tan_gamma_e],
                                "centre_mm": [float(c) for c in cone.centre_mm],
                                "method": cone.method},
        "conicity_3mm": c3,
        "flange_contact_mm": table.flange_contact_mm,
        "jumps_mm": list(table.jumps_mm),
        "hertz": hz,
        "creep_coefficients": creep,
        "contact": spec.to_dict() | {"name": spec.name},
        "flange_contact_left_mm": table.flange_contact_l_mm,
        "flange_contact_right_mm": table.flange_contact_r_mm,
        "max_amplitude_mm": top,
        "e_mm": table.e_mm,
        "two_point_at_centre": bool(table.two_point_l[k0] or table.two_point_r[k0]),
        "linearised": {"amplitude_mm": lin.amplitude_mm, "method": lin.method,
                       "conicity": lin.conicity, "gamma": float(lin.gamma[0]),
                       "delta": float(lin.delta[0]), "delta0_rad": lin.delta0,
                       "r0_m": lin.r0_m, "notes": list(lin.notes)},
        "notes": notes,
    }
    emit(args, obj, _contact_text(spec, table, cone, obj))


def _contact_text(spec, table, cone, obj) -> str:
    fc = obj["flange_contact_mm"]
    lines = [f"contact {spec.name}: gauge {spec.gauge_mm:g} mm, flange back "
             f"{spec.flange_back_mm:g} mm, wheel radius {spec.wheel_radius_mm:g} mm",
             f"  flange contact at {fc:.3f} mm" if fc is not None else
             "  no flange contact within the table",
             "  contact jumps at y = " + (", ".join(f"{j:g}" for j in obj["jumps_mm"])
                                          or "none") + " mm"]
    if obj["two_point_at_centre"]:
        lines.append("  near two-point contact at the centred position")
    c3 = obj["conicity_3mm"]
    lines.append(f"  equivalent conicity ({cone.method}) at 3 mm: "
                 + (f"{c3:.4f}" if c3 is not None else "none (beyond flange contact)"))
    lines.append(f"  {'amplitude (mm)':>14} {'tan gamma_e':>12}")
    step = max(1, len(cone.amplitude_mm) // 12)
    for a, t in list(zip(cone.amplitude_mm, cone.tan_gamma_e, strict=True))[::step]:
        lines.append(f"  {a:14.2f} {t:12.4f}")
    hz, cr = obj["hertz"], obj["creep_coefficients"]
    lines.append(f"  Hertz at the centred wheelset (left wheel; E {hz['young_pa']:.4g} Pa, nu "
                 f"{hz['poisson']:g}):")
    for i, q in enumerate(hz["wheel_load_n"]):
        who = "" if hz["trucks"][i] is None else f" ({_names(hz['trucks'][i])})"
        if not hz["valid"][i]:
            lines.append(f"    Q {1e-3 * q:.1f} kN{who}: not Hertzian (conformal)")
            continue
        lines.append(f"    Q {1e-3 * q:.1f} kN{who}: a {hz['a_mm'][i]:.2f} mm, b "
                     f"{hz['b_mm'][i]:.2f} mm, p0 {1e-6 * hz['p0_pa'][i]:.0f} MPa")
    lines.append(f"  creep coefficients per wheel (Kalker, mean over the {cr['amplitude_mm']:g} "
                 "mm motion and both wheels, as the model takes them; the report's Table 2-2: "
                 f"f11 {REPORT_CREEP['f11_n']:.4g} N, f33 {REPORT_CREEP['f33_n']:.4g} N):")
    for i, q in enumerate(cr["wheel_load_n"]):
        lines.append(f"    Q {1e-3 * q:.1f} kN: f11 {cr['f11_n'][i]:.4g} N, f12 "
                     f"{cr['f12_nm'][i]:.4g} N m, f22 {cr['f22_nm2'][i]:.4g} N m², f33 "
                     f"{cr['f33_n'][i]:.4g} N")
    li = obj["linearised"]
    lines.append(f"  linearised at {li['amplitude_mm']:g} mm: conicity {li['conicity']:.4g}, "
                 f"gamma {li['gamma']:.4g}, delta {li['delta']:.4g}, delta0 "
                 f"{li['delta0_rad']:.4g} rad, r0 {li['r0_m']:.4f} m")
    lines += [f"  note: {n}" for n in obj["notes"] + li["notes"]]
    return "\n".join(lines)


def _names(trucks) -> str:
    return ", ".join(trucks) if len(trucks) <= 3 else f"{len(trucks)} trucks"


def cmd_hunting(args) -> None:
    """``articss hunting``: quasi-linear hunting, critical speed against amplitude.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``hunting`` subcommand.
    """
    import numpy as np

    from ..studies.hunting import default_amplitudes, quasi_linear_hunting

    check_speed_range(args)
    if args.contact is None:
        raise UsageError("hunting needs --contact, e.g. --contact S1002/60E1/40")
    point = point_and_contact_from_args(args, contact=False)[0]
    amps = args.amplitudes_mm
    if amps is None and args.n_amplitudes is not None:
        from ..contact.linearise import max_amplitude_mm
        from ..contact.spec import parse_contact

        kw = {k: v for k, v in (("gauge_mm", args.gauge_mm),
                                ("wheel_radius_mm", args.wheel_radius_mm)) if v is not None}
        table = parse_contact(args.contact, **kw).table()
        amps = default_amplitudes(max_amplitude_mm(table, args.linearisation or "en15302"),
                                  args.n_amplitudes)
    res = quasi_linear_hunting(args.contact, point, amps,
                               method=args.linearisation or "en15302", vmin_kmh=args.vmin,
                               vmax_kmh=args.vmax, gauge_mm=args.gauge_mm,
                               wheel_radius_mm=args.wheel_radius_mm, n_jobs=args.jobs,
                               progress=progress_printer("quasi-linear hunting"))
    d = res.to_dict()
    lines = [f"quasi-linear hunting, {res.consist}, contact {res.contact} ({res.method}), "
             f"searched {args.vmin:g}-{args.vmax:g} km/h; flange contact at "
             + (f"{res.flange_contact_mm:.3f} mm" if res.flange_contact_mm is not None
                else "none"),
             f"{'A (mm)':>8} {'tan g_e':>8} {'gamma':>8} {'delta':>8} {'v_crit (km/h)':>14} "
             f"{'f (Hz)':>7}  largest element  outcome"]
    for k in range(res.amplitude_mm.size):
        o = res.outcome[k]
        vc = ("stable" if o == "stable" else f"< {args.vmin:g}" if o == "unstable_at_vmin"
              else f"{res.critical_speed_kmh[k]:.1f}")
        f = res.frequency_hz[k]
        fs = f"{f:.3f}" if np.isfinite(f) and o != "unstable_at_vmin" else "-"
        lines.append(f"{res.amplitude_mm[k]:8.3f} {res.tan_gamma_e[k]:8.4f} "
                     f"{res.gamma[k]:8.4f} {res.delta[k]:8.3f} {vc:>14} {fs:>7}  "
                     f"{res.largest_element[k] or '-':<15}  {o}")
    if res.lowest_critical_speed_kmh is not None:
        bound = " (upper bound: unstable at --vmin)" if res.lowest_is_upper_bound else ""
        lines.append(f"lowest critical speed {res.lowest_critical_speed_kmh:.1f} km/h at "
                     f"{res.lowest_at_amplitude_mm:.3f} mm{bound}")
    lines.append(f"reading: {res.reading()}")
    if res.unstable_at_vmin:
        lines.append(f"  unstable already at --vmin ({args.vmin:g} km/h) at some amplitude: "
                     "lower --vmin to locate it")
    lines += [f"  note: {n}" for n in res.notes]
    lines.append("(each search stops at the first crossing; the curve is the quasi-linear "
                 "estimate of the limit cycles, docs/contact.md)")
    emit(args, d, "\n".join(lines))


def register(subparsers) -> None:
    """Add the ``contact`` and ``hunting`` subcommands.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("contact", help="contact geometry, equivalent conicity, Hertz "
                              "and creep coefficients of a wheel-rail pair",
                              description="Contact geometry of a wheel-rail pair: equivalent "
                              "conicity (EN 15302) against amplitude, flange contact, contact "
                              "jumps, Hertz ellipses and Kalker's creep coefficients at the "
                              "static wheel loads of the consist, and the linearised "
                              "parameters of the lateral model.")
    p.add_argument("--wheel", default="S1002", metavar="NAME|FILE",
                   help="wheel profile: S1002, or a file (two columns y z in mm, MiniProf "
                        ".whl)")
    p.add_argument("--rail", default="60E1", metavar="NAME|FILE",
                   help="rail profile: 60E1 (= UIC60), or a file (MiniProf .ban, two "
                        "columns)")
    p.add_argument("--inclination", type=int_arg(0, 100), default=40, metavar="N",
                   help="rail inclination 1:N (20, 30, 40; 10..100), 0 for vertical rails")
    p.add_argument("--gauge-mm", type=float_arg(1400.0, 1470.0, unit="mm"), default=None,
                   metavar="MM", help="track gauge, mm (default: 1435)")
    p.add_argument("--wheel-radius-mm", type=float_arg(300.0, 600.0, unit="mm"), default=None,
                   metavar="MM", help="nominal wheel radius, mm (default: 460)")
    p.add_argument("--flange-back-mm", type=float_arg(1340.0, 1380.0, unit="mm"),
                   default=None, metavar="MM", help="flange-back spacing, mm (default: 1360)")
    p.add_argument("--amplitudes-mm", type=amplitudes_arg, default=None, metavar="A1,A2,...",
                   help="amplitudes of the equivalent conicity, mm (default: 0.5 mm to flange "
                        "contact in 0.1 mm steps); beyond flange contact: exit 2")
    p.add_argument("--amplitude-mm", type=float_arg(0.0, 30.0, lo_open=True, unit="mm"),
                   default=None, metavar="MM",
                   help="amplitude of the linearised parameters and creep coefficients, mm "
                        "(default: 3)")
    p.add_argument("--method", choices=CONICITY_METHODS, default="en15302",
                   help="equivalent-conicity method")
    p.add_argument("--wheel-load-kn", type=float_arg(1.0, 500.0, unit="kN"), default=None,
                   metavar="KN", help="one wheel load for Hertz and Kalker, kN (default: the "
                                      "static wheel loads of the consist of --params, --cars, "
                                      "--model, --mixed)")
    add_common_options(p)
    p.set_defaults(func=cmd_contact)

    p = subparsers.add_parser("hunting", help="quasi-linear hunting: critical speed against "
                              "the amplitude of the wheel-rail motion",
                              description="Quasi-linear hunting: the contact of --contact is "
                              "linearised at each amplitude (conicity, gamma, delta, creep "
                              "coefficients at the static loads) and the critical speed of the "
                              "consist searched; falling with amplitude means a subcritical "
                              "Hopf bifurcation, the lowest point estimates the nonlinear "
                              "critical speed.")
    add_common_options(p, max_cars=DENSE_MAX_CARS)
    add_speed_range(p)
    add_gyroscopic_option(p)
    add_contact_options(p, amplitude=False, required=True)
    p.add_argument("--amplitudes-mm", type=amplitudes_arg, default=None, metavar="A1,A2,...",
                   help="amplitudes, mm, below flange contact (default: 20 from 0.1 mm to "
                        "flange contact); beyond flange contact: exit 2")
    p.add_argument("--n-amplitudes", type=int_arg(2, 200), default=None, metavar="N",
                   help="N evenly spaced amplitudes from 0.1 mm to flange contact (instead of "
                        "20)")
    p.add_argument("--jobs", type=jobs_arg, default=None, metavar="N",
                   help="parallel workers, 1..256 (default: one per core)")
    p.set_defaults(func=cmd_hunting)
