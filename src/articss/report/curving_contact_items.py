"""Report items of curving on real wheels and rails (issue 23): the consist on a 4000 m and a
600 m curve with S1002/60E1 at 1:40 (offsets, Y/Q against Nadal and EN 14363, ΣY against
Prud'homme from the static loads), the sweep over radius with the radius of first flange
contact, the articulated consist against its equivalent conventional one, and the
stability-curving trade-off recomputed on the contact.

They form the section "Beyond the report: curving on real wheels and rails"
(:data:`CONTACT_SECTION`), after the linear curving of "curving and arrangement". Quick mode:
a 3-car consist, eight radii, a 2 x 2 trade-off grid.
"""

from __future__ import annotations

import html

import numpy as np

from ..results import csv_text
from .page import fmt_value

__all__ = ["add_contact_curving_items", "CONTACT_SECTION", "CONTACT_PAIR", "CONTACT_CURVES"]

#: Section of these items; its title is in :func:`articss.report.page.render_page`.
CONTACT_SECTION = "curving-contact"
#: The wheel-rail pair of the items: new S1002 wheels on 60E1 rails inclined at 1:40.
CONTACT_PAIR = "S1002/60E1/40"
#: The curves of the first item: (radius m, cant deficiency m).
CONTACT_CURVES = ((4000.0, 0.0), (4000.0, 0.1), (600.0, 0.0), (600.0, 0.1))


def _flags(w) -> str:
    """A wheelset's flags, as the CLI prints them."""
    from ..curving.results import Y_OVER_Q_LIMIT

    out = [f for f, on in (("flange (two-point)", w.flange_contact),
                           ("two-point", w.two_point and not w.flange_contact),
                           ("Y/Q > Nadal", not w.nadal_ok),
                           ("Y/Q > 0.8", w.max_y_over_q > Y_OVER_Q_LIMIT),
                           ("ΣY > Prud'homme", not w.prudhomme_ok),
                           ("creep saturated", w.creep_saturated)) if on]
    return ", ".join(out) or "-"


def _summary_row(res, lin) -> tuple:
    """One curve's worst values beside their limits, and the linear model's offset."""
    if not res.equilibrium:
        return (f"{res.radius_m:.0f}", f"{1e3 * res.cant_deficiency_m:.0f}",
                html.escape(res.reason or "no equilibrium"), "", "", "", "", "", "", "")
    worst_yq = max(res.wheelsets, key=lambda w: w.max_y_over_q)
    worst_sy = max(res.wheelsets, key=lambda w: abs(w.track_shift_force) / w.prudhomme_limit)
    nadal = min(x.nadal_limit for w in res.wheelsets for x in w.wheels)
    return (f"{res.radius_m:.0f}", f"{1e3 * res.cant_deficiency_m:.0f}",
            fmt_value(1e3 * res.max_y, ".2f"), fmt_value(1e3 * lin.max_y, ".2f"),
            fmt_value(1e3 * res.max_attack, ".2f"),
            f"{worst_yq.max_y_over_q:.3f} ({html.escape(worst_yq.name)})",
            f"{nadal:.2f} / 0.8",
            f"{1e-3 * abs(worst_sy.track_shift_force):.1f} / "
            f"{1e-3 * worst_sy.prudhomme_limit:.1f} ({html.escape(worst_sy.name)})",
            f"{sum(w.flange_contact for w in res.wheelsets)} / "
            f"{sum(w.two_point for w in res.wheelsets)}",
            "yes" if res.creep_saturated else "no")


def add_contact_curving_items(r) -> None:
    """Add the curving-on-real-wheels items to a run.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method.
    """
    n = 3 if r.quick else r.n
    r.head("contact_4000_max_y_mm", f"Largest offset on S1002/60E1 1:40, {n} cars, "
           "R = 4000 m, 0 mm cant deficiency", "mm", None, fmt=".2f")
    r.head("contact_600_max_y_over_q", f"Largest wheel Y/Q on S1002/60E1 1:40, {n} cars, "
           "R = 600 m, 100 mm cant deficiency", "", None, fmt=".3f")
    r.head("contact_min_radius_m", f"Radius of first flange contact on S1002/60E1 1:40, "
           f"{n} cars, 0 mm cant deficiency", "m", None, fmt=".0f")

    def on_curves():
        from ..curving.contact import contact_setup, curve_contact
        from ..curving.steady import curve, curving_basis
        from ..models.lateral import lateral_model

        model = lateral_model(r.consist(n))
        setup = contact_setup(model, CONTACT_PAIR)
        basis = curving_basis(model)
        rows, results, csv_rows = [], {}, []
        for radius, hd in CONTACT_CURVES:
            res = curve_contact(None, radius, setup=setup, cant_deficiency_m=hd)
            lin = curve(model, radius, cant_deficiency_m=hd, basis=basis)
            results[radius, hd] = res
            rows.append(_summary_row(res, lin))
            for w in res.wheelsets:
                out = next(x for x in w.wheels if x.outer)
                inn = next(x for x in w.wheels if not x.outer)
                csv_rows.append({
                    "radius_m": radius, "cant_deficiency_mm": 1e3 * hd, "wheelset": w.name,
                    "y_rel_mm": 1e3 * w.y_rel, "attack_mrad": 1e3 * w.attack_angle,
                    "y_over_q_outer": out.y_over_q, "y_over_q_inner": inn.y_over_q,
                    "nadal_limit": out.nadal_limit, "y_over_q_limit": 0.8,
                    "sigma_y_kn": 1e-3 * w.track_shift_force,
                    "prudhomme_limit_kn": 1e-3 * w.prudhomme_limit,
                    "wear_number_n": w.wear_number, "flange_contact": w.flange_contact,
                    "two_point": w.two_point, "creep_saturated": w.creep_saturated,
                    "nadal_ok": w.nadal_ok, "prudhomme_ok": w.prudhomme_ok})
        gentle, sharp = results[4000.0, 0.0], results[600.0, 0.1]
        r.results["curving-contact"] = sharp
        if gentle.equilibrium:
            r.set_head("contact_4000_max_y_mm", 1e3 * gentle.max_y)
        if sharp.equilibrium:
            r.set_head("contact_600_max_y_over_q", sharp.max_y_over_q)
        detail = [(html.escape(w.name), fmt_value(1e3 * w.y_rel, ".2f"),
                   fmt_value(1e3 * w.attack_angle, ".2f"),
                   fmt_value(next(x for x in w.wheels if x.outer).y_over_q, ".3f"),
                   fmt_value(next(x for x in w.wheels if not x.outer).y_over_q, ".3f"),
                   fmt_value(1e-3 * w.track_shift_force, ".1f"),
                   fmt_value(1e-3 * w.prudhomme_limit, ".1f"), fmt_value(w.wear_number, ".1f"),
                   html.escape(_flags(w))) for w in sharp.wheelsets]
        wc = setup.contact
        onset = 1e3 * min(o for o in wc.flange_onset_m if o is not None)
        txt = (f"<p>The {n}-car consist on new S1002 wheels and 60E1 rails at 1:40 (gauge "
               f"1435 mm, flange back 1360 mm): every wheelset's contact forces from the "
               f"contact table (rolling radii, contact angles, roll, the table's two-point "
               f"bands and the two-point flange face beyond {onset:.2f} mm), normal loads "
               f"from the static loads of the masses and each wheelset's roll equilibrium, "
               f"Polach's creep law with mu = {setup.mu:g}, and the suspension and bodies "
               f"of the same lateral model (<code>articss.curving.curve_contact</code>, "
               f"docs/curving.md). Flange contact is a result here (two-point contact, Y/Q "
               f"against Nadal's limit for the profile's {np.degrees(wc.flange_angle_rad[0]):.1f}"
               f"° flange and mu, and EN 14363's 0.8), not an invalidity. The linear model's "
               f"largest offset (constant conicity {r.params['conicity']:g}) is shown beside "
               f"for comparison: it puts the wheelsets on their flanges below about 7400 m. "
               f"Left curves; the table below the summary is R = 600 m, 100 mm cant "
               f"deficiency.</p>")
        cp = sharp.plot() if sharp.equilibrium else gentle.plot()
        formats = {k: ".6g" for k in csv_rows[0] if isinstance(csv_rows[0][k], float)}
        return (txt + r.table(["R (m)", "h_d (mm)", "largest |y| (mm)", "linear model (mm)",
                               "largest attack (mrad)", "largest Y/Q", "Nadal / EN 14363",
                               "largest |ΣY| / Prud'homme (kN)", "flange / two-point "
                               "wheelsets", "creep saturated"], rows)
                + r.save(cp.figure, "curving-contact", "R = 600 m, 100 mm cant deficiency on "
                         "S1002/60E1 1:40: offset with the flange onset, angle of attack, "
                         "every wheel's Y/Q with Nadal's and EN 14363's limits, ΣY over "
                         "Prud'homme's.")
                + r.table(["wheelset", "y_rel (mm)", "attack (mrad)", "Y/Q outer",
                           "Y/Q inner", "ΣY (kN)", "Prud'homme (kN)", "wear number (N)",
                           "flags"], detail)
                + r.csv_text("curving-contact", csv_text(csv_rows, list(csv_rows[0]),
                                                         formats=formats)))

    r.add(CONTACT_SECTION, "curving-contact", "Curving on S1002/60E1 1:40: a 4000 m and a "
          "600 m curve", on_curves)

    def sweep():
        from ..curving.studies import curving_sweep

        radii = np.geomspace(150.0, 10000.0, 8 if r.quick else 25)
        cds = np.array([0.0, 0.1])
        sw = curving_sweep(r.consist(n), radii, cds, contact=CONTACT_PAIR)
        r.results["curving-contact-sweep"] = sw
        if np.isfinite(sw.min_radius_m[0]):
            r.set_head("contact_min_radius_m", float(sw.min_radius_m[0]))
        mins = ", ".join(f"{1e3 * c:.0f} mm: {fmt_value(m, '.0f')} m"
                         for c, m in zip(sw.cant_deficiencies_m, sw.min_radius_m, strict=True))
        rows = [(f"{rad:.0f}", *(item for i in range(cds.size) for item in (
                    fmt_value(1e3 * sw.max_y[i, j], ".2f"),
                    fmt_value(sw.max_y_over_q[i, j], ".3f"),
                    fmt_value(sw.max_shift_ratio[i, j], ".3f"),
                    ("flange" if sw.flange_contact[i, j] else "-") if sw.valid[i, j]
                    else "no equilibrium")))
                for j, rad in enumerate(radii)]
        csv_rows = [{"cant_deficiency_mm": 1e3 * hd, "radius_m": rad,
                     "max_y_mm": 1e3 * sw.max_y[i, j], "max_attack_mrad": 1e3 * sw.max_attack[i, j],
                     "max_y_over_q": sw.max_y_over_q[i, j], "max_wear_n": sw.max_wear[i, j],
                     "max_sigma_y_ratio": sw.max_shift_ratio[i, j],
                     "flange_contact": bool(sw.flange_contact[i, j]),
                     "equilibrium": bool(sw.valid[i, j])}
                    for i, hd in enumerate(cds) for j, rad in enumerate(radii)]
        formats = {k: ".6g" for k in ("cant_deficiency_mm", "radius_m", "max_y_mm",
                                      "max_attack_mrad", "max_y_over_q", "max_wear_n",
                                      "max_sigma_y_ratio")}
        txt = (f"<p>Worst wheelset over radius on {CONTACT_PAIR} ({n} cars), each curve solved "
               f"from its neighbour. The radius of first flange contact (the largest radius "
               f"at which a wheel touches its flange face): {mins}; the linear model of "
               f"issue 15 gives about 7370 m at 0 mm for 10 cars. Largest Y/Q against "
               f"Nadal's limit {sw.nadal_limit:.2f} (mu = 0.3) and EN 14363's 0.8; ΣY over "
               f"Prud'homme's 10 + P/3 kN with P the static axle load.</p>")
        header = ["R (m)"] + [f"{h} ({1e3 * c:.0f} mm)" for c in cds
                              for h in ("largest |y| (mm)", "Y/Q", "ΣY/limit", "flange")]
        cp = sw.plot()
        return (txt + r.save(cp.figure, "curving-contact-sweep", "Worst wheelset over radius "
                             "on S1002/60E1 1:40, one line per cant deficiency; squares: "
                             "two-point flange contact.")
                + r.table(header, rows)
                + r.csv_text("curving-contact-sweep",
                             csv_text(csv_rows, list(csv_rows[0]), formats=formats)))

    r.add(CONTACT_SECTION, "curving-contact-sweep", "Curving on S1002/60E1 over radius: the "
          "radius of first flange contact", sweep)

    def compare():
        from ..curving.studies import compare_conventional

        cmp = compare_conventional(r.consist(n), 600.0, 0.1, vmin_kmh=r.vmin,
                                   vmax_kmh=r.vmax, contact=CONTACT_PAIR)
        s = cmp.summary()
        rows = [(name, fmt_value(s[name]["max_y_mm"], ".2f"),
                 fmt_value(s[name]["max_attack_mrad"], ".2f"),
                 fmt_value(s[name]["max_y_over_q"], ".3f"),
                 fmt_value(s[name]["max_shift_ratio"], ".3f"),
                 fmt_value(s[name]["max_wear_n"], ".1f"),
                 "yes" if s[name]["flange_contact"] else "no",
                 fmt_value(s[name]["min_radius_no_flange_m"], ".0f"),
                 fmt_value(s[name]["critical_kmh"], ".1f"))
                for name in ("articulated", "conventional")]
        txt = (f"<p>The articulated consist against its equivalent conventional consist (same "
               f"bodies, length over couplers and mass per axle; "
               f"<code>articss.curving.studies.equivalent_conventional</code>) on R = 600 m "
               f"with 100 mm cant deficiency on {CONTACT_PAIR}. The critical speeds are the "
               f"lateral models' with the report's constant conicity (the contact's "
               f"linearised parameters are issue 22's).</p>")
        return txt + r.table(["consist", "largest |y| (mm)", "largest attack (mrad)",
                              "largest Y/Q", "largest ΣY/limit", "largest wear number (N)",
                              "flange contact", "first flange contact, 100 mm (m)",
                              "critical speed (km/h)"], rows)

    r.add(CONTACT_SECTION, "curving-contact-compare", "Articulated against conventional on "
          "S1002/60E1, R = 600 m", compare)

    def tradeoff():
        from ..curving.studies import curving_tradeoff

        p = r.params
        kp = (np.array([0.1, 1.0]) if r.quick else np.array([0.1, 0.3, 1.0])) * p["k_px"]
        ky = (np.array([0.0, 2.0]) if r.quick else np.array([0.0, 1.0, 4.0])) * p["k_jtm"]
        tr = curving_tradeoff(r.consist(n), kp, ky, radius_m=600.0, cant_deficiency_m=0.1,
                              vmin_kmh=r.vmin, vmax_kmh=r.vmax, n_jobs=r.n_jobs,
                              contact=CONTACT_PAIR)
        r.results["curving-contact-tradeoff"] = tr
        rows = [(fmt_value(pt["k_px"], ".3g"), fmt_value(pt["k_yaw"], ".3g"),
                 fmt_value(pt["critical_kmh"], ".1f"),
                 fmt_value(1e3 * pt["max_attack"], ".2f"), fmt_value(pt["max_wear"], ".1f"),
                 "yes" if pt["valid"] else "no equilibrium")
                for pt in tr.points("all")]
        front = ", ".join(f"k_px {pt['k_px']:.3g}, k_yaw {pt['k_yaw']:.3g}"
                          for pt in tr.points("pareto"))
        txt = (f"<p>The stability-curving trade-off recomputed with the contact: the largest "
               f"angle of attack on R = 600 m with 100 mm cant deficiency on {CONTACT_PAIR} "
               f"(where curving matters; the linear trade-off above needs 8000 m to stay off "
               f"the flange) against the critical speed of the lateral model, over the "
               f"primary longitudinal and the car-to-truck yaw stiffness. Pareto front: "
               f"{html.escape(front)}.</p>")
        cp = tr.plot()
        return (txt + r.save(cp.figure, "curving-contact-tradeoff", "Critical speed against "
                             "the largest angle of attack on S1002/60E1, R = 600 m.")
                + r.table(["k_px (N/m)", "k_yaw (N m/rad)", "critical speed (km/h)",
                           "largest attack (mrad)", "largest wear number (N)",
                           "equilibrium"], rows))

    r.add(CONTACT_SECTION, "curving-contact-tradeoff", "Stability against curving on "
          "S1002/60E1", tradeoff)
