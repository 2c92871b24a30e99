"""Report items of steady curving (issue 15): the consist on a stated curve, curves over radius
and cant deficiency, the articulated consist against its equivalent conventional one, and the
stability-curving trade-off the report names.

They belong to the section "Beyond the report: curving and arrangement"
(:data:`articss.report.beyond.CURVING_SECTION`) and are listed in
:data:`articss.report.beyond.CURVING_ARRANGEMENT_PARTS`. Quick mode: a 3-car consist and a
2 x 2 trade-off grid.
"""

from __future__ import annotations

import html

import numpy as np

from ..results import csv_text
from .page import fmt_value

__all__ = ["add_curving_items", "CURVING_SECTION"]

#: Section of these items (the same string as ``beyond.CURVING_SECTION``; kept here so that
#: this module does not import ``beyond``, which lists it).
CURVING_SECTION = "curving-arrangement"


def _curve_text(res) -> str:
    """One sentence on the validity of a curving result."""
    if res.linear_valid:
        return "no wheelset reaches the flange: the linear result holds."
    first = next(w for w in res.wheelsets if w.flange_contact)
    return (f"<b>FLANGE CONTACT</b> at {html.escape(first.name)} "
            f"({1e3 * abs(first.y_rel):.1f} mm > {1e3 * res.flange_clearance:.1f} mm): the "
            f"linear result is invalid beyond this point and is shown only to locate it.")


def add_curving_items(r) -> None:
    """Add the curving items to a run.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method.
    """
    from ..curving.studies import TRADEOFF_CURVE

    n = 3 if r.quick else r.n
    R = TRADEOFF_CURVE["radius_m"]
    cd = TRADEOFF_CURVE["cant_deficiency_m"]
    r.head("beyond_min_radius_m", f"Smallest radius without flange contact, {n} cars, "
           f"{1e3 * cd:.0f} mm cant deficiency", "m", None, fmt=".0f")
    r.head("beyond_curving_attack_mrad", f"Largest angle of attack, {n} cars, R = {R:.0f} m, "
           f"{1e3 * cd:.0f} mm cant deficiency", "mrad", None, fmt=".3f")

    def on_curve():
        from ..curving.steady import curve, curving_basis, min_radius_no_flange
        from ..models.lateral import lateral_model

        model = lateral_model(r.consist(n))
        basis = curving_basis(model)  # one factorisation for the curve and its flange limit
        res = curve(model, R, cant_deficiency_m=cd, basis=basis)
        lim = min_radius_no_flange(model, cant_deficiency_m=cd, basis=basis)
        r.results["beyond-curving"] = res
        r.set_head("beyond_curving_attack_mrad", 1e3 * res.max_attack)
        if lim.radius_m is not None and np.isfinite(lim.radius_m):
            r.set_head("beyond_min_radius_m", float(lim.radius_m))
        cp = res.plot()
        rows = [(html.escape(w.name), fmt_value(1e3 * w.y_rel, ".2f"),
                 fmt_value(1e3 * w.attack_angle, ".3f"), fmt_value(w.wear_number, ".2f"),
                 fmt_value(1e-3 * w.rail_lateral, ".2f"),
                 fmt_value(1e-3 * w.track_shift_force, ".2f"),
                 fmt_value(1e-3 * w.prudhomme_limit, ".1f"),
                 "yes" if w.flange_contact else "no") for w in res.wheelsets]
        p = r.params
        txt = (f"<p>The report's first suggestion for future work: the curving of the train "
               f"set with its own linear model. The {n}-car consist on a right-hand curve of "
               f"R = {R:.0f} m with {1e3 * cd:.0f} mm cant deficiency, solved as the steady "
               f"state <code>K q = f</code> of the same assembled elements as the stability "
               f"model (docs/curving.md); {_curve_text(res)} The smallest radius without flange "
               f"contact at this cant deficiency is "
               f"{fmt_value(lim.radius_m, '.0f')} m (first at "
               f"{html.escape(str(lim.wheelset))}); the flange clearance is "
               f"{1e3 * p['flange_clearance']:.1f} mm (assumed, 5-10 mm, "
               f"docs/curving.md). With the baseline conicity {p['conicity']:g} a wheelset "
               f"needs a r0/(lambda R) = "
               f"{1e3 * p['a'] * p['r0'] / (p['conicity'] * R):.2f} mm of offset to roll "
               f"radially here, so only gentle curves are within the linear range; real "
               f"profiles gain conicity with the offset (a non-linear effect this model "
               f"leaves out). Yaw dampers do nothing in steady state.</p>")
        return (txt + r.save(cp.figure, "beyond-curving", "Steady curving per wheelset: "
                             "lateral offset with the flange clearance, angle of attack and "
                             "wear number.")
                + r.table(["wheelset", "y_rel (mm)", "attack (mrad)", "wear number (N)",
                           "lateral rail force (kN)", "ΣY (kN)", "Prud'homme (kN)",
                           "flange contact"], rows))

    r.add(CURVING_SECTION, "beyond-curving", "Steady curving of the articulated consist",
          on_curve)

    def sweep_and_compare():
        from ..curving.studies import compare_conventional, curving_sweep

        consist = r.consist(n)
        radii = np.geomspace(2000.0, 20000.0, 7 if r.quick else 19)
        cds = np.array([0.0, 0.05, 0.1, 0.15])
        sw = curving_sweep(consist, radii, cds)
        cp = sw.plot()
        cmp = compare_conventional(consist, R, cd, vmin_kmh=r.vmin, vmax_kmh=r.vmax)
        s = cmp.summary()
        eq = cmp.equivalence
        rows = [(name, fmt_value(s[name]["max_attack_mrad"], ".3f"),
                 fmt_value(s[name]["max_wear_n"], ".2f"), fmt_value(s[name]["max_y_mm"], ".2f"),
                 "yes" if s[name]["linear_valid"] else "no (flange contact)",
                 fmt_value(s[name]["min_radius_no_flange_m"], ".0f"),
                 fmt_value(s[name]["critical_kmh"], ".1f"))
                for name in ("articulated", "conventional")]
        mins = ", ".join(f"{1e3 * c:.0f} mm: {fmt_value(m, '.0f')} m"
                         for c, m in zip(sw.cant_deficiencies_m, sw.min_radius_m, strict=True))
        txt = (f"<p>Worst wheelset over radius and cant deficiency (one factorisation, every "
               f"curve a combination of unit solutions); the smallest radius without flange "
               f"contact per cant deficiency: {mins}. Below: the articulated consist against "
               f"an equivalent conventional one (same number of bodies, same length over "
               f"couplers, same mass per axle and wheel load; "
               f"<code>curving_studies.equivalent_conventional</code>): "
               f"{_equivalence_text(eq)}.</p>")
        return (txt + r.save(cp.figure, "beyond-curving-sweep", "Worst-wheelset offset, angle "
                             "of attack and wear number over radius, one line per cant "
                             "deficiency; hollow where a wheelset is in flange contact.")
                + r.table(["consist", "largest attack (mrad)", "largest wear number (N)",
                           "largest offset (mm)", f"linear at R = {R:.0f} m",
                           "min radius, no flange (m)", "critical speed (km/h)"], rows))

    r.add(CURVING_SECTION, "beyond-curving-sweep", "Curving over radius and cant deficiency; "
          "articulated against conventional", sweep_and_compare)

    def tradeoff():
        from ..curving.studies import curving_tradeoff

        consist = r.consist(n)
        p = r.params
        kp = (np.array([0.1, 1.0]) if r.quick else np.array([0.1, 0.2, 0.4, 1.0])) * p["k_px"]
        ky = (np.array([0.0, 2.0]) if r.quick else np.array([0.0, 1.0, 2.0, 4.0])) * p["k_jtm"]
        tr = curving_tradeoff(consist, kp, ky, vmin_kmh=r.vmin, vmax_kmh=r.vmax,
                              n_jobs=r.n_jobs)
        r.results["beyond-curving-tradeoff"] = tr
        cp = tr.plot()
        rows = [(fmt_value(pt["k_px"], ".3g"), fmt_value(pt["k_yaw"], ".3g"),
                 fmt_value(pt["critical_kmh"], ".1f"),
                 fmt_value(1e3 * pt["max_attack"], ".3f"), fmt_value(pt["max_wear"], ".2f"),
                 "yes" if pt["pareto"] else "", "yes" if pt["valid"] else "no")
                for pt in _points(tr)]
        txt = (f"<p>The conflict the report names: the primary yaw stiffness (through the "
               f"longitudinal stiffness k_px per axle box) and the car-to-truck yaw stiffness "
               f"that raise the critical speed worsen curving. {n} cars, R = "
               f"{tr.radius_m:.0f} m, {1e3 * tr.cant_deficiency_m:.0f} mm cant deficiency; "
               f"the Pareto front (largest critical speed, smallest angle of attack) excludes "
               f"points in flange contact.</p>")
        return (txt + r.save(cp.figure, "beyond-curving-tradeoff", "Critical speed against "
                             "the largest angle of attack over k_px and the car-to-truck yaw "
                             "stiffness; the Pareto front joined.")
                + r.table(["k_px (N/m)", "k_yaw (N m/rad)", "critical speed (km/h)",
                           "largest attack (mrad)", "largest wear number (N)", "Pareto",
                           "linear (no flange)"], rows)
                + r.csv_text("beyond-curving-tradeoff", _tradeoff_csv(tr)))

    r.add(CURVING_SECTION, "beyond-curving-tradeoff", "Stability against curving: primary "
          "yaw and car-to-truck yaw stiffness", tradeoff)


def _equivalence_text(eq: dict) -> str:
    """The two consists' length, bodies, axles and mass per axle, as text."""
    return "; ".join(f"{name}: {d['length_m']:.1f} m, {d['bodies']} bodies on {d['axles']} "
                     f"axles, {d['mass_per_axle_kg']:.0f} kg per axle, wheel load "
                     f"{1e-3 * d['w_app_n']:.0f} kN" for name, d in eq.items())


def _points(tr) -> list[dict]:
    """Every grid point of a trade-off, marked whether it is on the Pareto front."""
    front = {(float(pt["k_px"]), float(pt["k_yaw"])) for pt in tr.points("pareto")}
    return [dict(pt, pareto=(pt["k_px"], pt["k_yaw"]) in front) for pt in tr.points("all")]


def _tradeoff_csv(tr) -> str:
    """The trade-off grid as CSV text (:func:`articss.results.csv_text`)."""
    rows = [{"k_px_n_per_m": pt["k_px"], "k_yaw_nm_per_rad": pt["k_yaw"],
             "critical_speed_kmh": pt["critical_kmh"], "max_attack_mrad": 1e3 * pt["max_attack"],
             "max_wear_n": pt["max_wear"], "pareto": bool(pt["pareto"]),
             "linear_valid": bool(pt["valid"])} for pt in _points(tr)]
    formats = {"k_px_n_per_m": ".6g", "k_yaw_nm_per_rad": ".6g", "critical_speed_kmh": ".4f",
               "max_attack_mrad": ".6g", "max_wear_n": ".6g"}
    return csv_text(rows, [*formats, "pareto", "linear_valid"], formats=formats)
