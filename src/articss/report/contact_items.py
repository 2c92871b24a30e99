"""Report items of the real wheel-rail contact (issue 22): "Beyond the report: real wheels and
rails".

The report types its wheel-rail interface (lambda = 0.025, Gamma, Delta, the creep
coefficients, W_app). These items start from the S1002 wheel on 60E1 rails at 1:20, 1:30 and
1:40 (gauge 1435 mm): contact points and the rolling-radius difference, the equivalent
conicity against amplitude (with an EN 15302 reference case and its tolerance band as the
check of the method), Hertz ellipses and Kalker's creep coefficients at the consist's static
wheel loads beside the report's Table 2-2 values and the loads those imply, the critical speed
with the linearised parameters (and the report's Table 2-3 beside the same with the cone's
Gamma, Delta and Hertz creep coefficients), and quasi-linear hunting. Quick mode: 3 cars, 8
amplitudes.
"""

from __future__ import annotations

import functools
import html

import numpy as np

from ..results import csv_text
from .page import fmt_value

__all__ = ["add_contact_items", "CONTACT_SECTION", "PAIR", "INCLINATIONS"]

#: Section of these items (its title is in :func:`articss.report.page.render_page`).
CONTACT_SECTION = "contact"
#: The wheel-rail pair of the section and the rail inclinations shown.
PAIR = "S1002/60E1"
INCLINATIONS = (20, 30, 40)
#: Amplitude (mm) of the linearised parameters (EN 15302's reference).
AMPLITUDE_MM = 3.0
#: The report's Table 2-3 conicities and critical speeds (km/h).
TABLE_2_3 = ((0.015, 240.0), (0.025, 311.0), (0.035, 330.0), (0.045, 321.0), (0.055, 306.0))

_CREEP = ("f11", "f12", "f22", "f33")


def _speeds(r, n, changes):
    """Critical speeds (rows of :func:`articss.studies.critical_point`) of several parameter
    changes on ``n`` cars of the run, through the one runner."""
    from ..parallel import run
    from ..studies.sweeps import critical_point

    fn = functools.partial(critical_point, n_cars=n, params=r.params, vmin_kmh=r.vmin,
                           vmax_kmh=r.vmax)
    return run(fn, changes, n_jobs=r.n_jobs)


def _v(row) -> str:
    if row["outcome"] == "stable":
        return "stable"
    if row["outcome"] == "unstable_at_vmin":
        return f"&lt; {row['critical_speed_kmh']:g}"
    return f"{row['critical_speed_kmh']:.1f}"


def add_contact_items(r) -> None:
    """Add the "real wheels and rails" items to a run.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method.
    """
    n = 3 if r.quick else r.n
    r.head("beyond_contact_conicity_3mm", f"Equivalent conicity of {PAIR} at 1:40, 3 mm "
           "(EN 15302)", "", None, ".4f")
    r.head("beyond_contact_critical_kmh", f"Critical speed with {PAIR}/40 linearised at "
           f"3 mm ({n} cars)", "km/h", None, ".1f")
    r.head("beyond_hunting_lowest_kmh", f"Lowest quasi-linear hunting speed, {PAIR}/40 "
           f"({n} cars)", "km/h", None, ".1f")

    def tables():
        from ..contact import parse_contact

        if "contact-tables" not in r.cache:
            r.cache["contact-tables"] = {i: parse_contact(f"{PAIR}/{i}").table()
                                         for i in INCLINATIONS}
        return r.cache["contact-tables"]

    def geometry():
        from ..contact import equivalent_conicity

        tabs = tables()
        cp = tabs[40].plot()
        rows, csv_rows = [], []
        for i, t in tabs.items():
            c = equivalent_conicity(t, [1.0, 2.0, 3.0, 4.0])
            k0 = int(np.argmin(np.abs(t.y_mm)))
            rows.append((f"1:{i}", fmt_value(t.flange_contact_mm, ".3f"),
                         ", ".join(f"{j:g}" for j in t.jumps_mm if j > 0) or "none",
                         *(fmt_value(x, ".3f") for x in c.tan_gamma_e),
                         fmt_value(float(t.delta_l_rad[k0]) * 1e3, ".1f"),
                         fmt_value(t.e_mm, ".1f"),
                         "yes" if t.two_point_l[k0] else "no"))
        for k in range(0, tabs[40].y_mm.size, 5):
            csv_rows.append({"y_mm": float(tabs[40].y_mm[k]), **{
                f"delta_r_mm_1_{i}": float(t.delta_r_mm[k]) for i, t in tabs.items()}})
        txt = ("<p>The report's wheel is a cone (\"a tread with a constant conicity λ; the "
               "flange is not modeled\"). A real S1002 wheel on 60E1 rails, gauge 1435 mm, "
               "flange back 1360 mm, 920 mm wheels, rigid profiles without wheelset roll (the "
               "EN 15302 convention; docs/contact.md): the contact points on the profiles at "
               "three lateral shifts and the rolling-radius difference Δr(y), at 1:40. At 1:40 "
               "the S1002 tread nearly fits the R300 crown: the contact jumps across the tread "
               "at 0.235 mm and Δr rises steeply there; at 1:20 the contact stays on a nearly "
               "cylindrical band up to the flange.</p>")
        return (txt + r.save(cp.figure, "beyond-contact-geometry", "S1002 on 60E1 at 1:40: "
                             "left wheel on its rail at three shifts; Δr(y) with the jumps and "
                             "flange contact.")
                + r.table(["inclination", "flange contact (mm)", "jumps, y > 0 (mm)",
                           "tan γe 1 mm", "2 mm", "3 mm", "4 mm", "δ0 (mrad)",
                           "e (mm)", "near two-point at centre"], rows)
                + r.csv_text("beyond-contact-delta-r", csv_text(
                    csv_rows, ["y_mm", *[f"delta_r_mm_1_{i}" for i in INCLINATIONS]])))

    r.add(CONTACT_SECTION, "beyond-contact-geometry", f"Contact geometry of {PAIR}: contact "
          "points and rolling-radius difference", geometry)

    def conicity():
        from ..contact import contact_geometry, en15302_case, equivalent_conicity
        from ..contact.linearise import max_amplitude_mm
        from ..plotting import axes_grid, conicity_plot

        tabs = tables()
        case = en15302_case("E1")
        t_e1 = contact_geometry(**case.geometry_kwargs(), y_max_mm=8.0)
        a_e1 = case.amplitude_mm[case.amplitude_mm <= max_amplitude_mm(t_e1)]
        e1 = equivalent_conicity(t_e1, a_e1)
        axes = axes_grid(None, 1, 2, figsize=(11, 4.2))[0]
        conicity_plot(e1, ax=axes[0], reference=case)
        axes[0].set_title("method check: EN 15302 case E1 from its UIC 519 profiles")
        curves, csv_rows = {}, []
        for k, (i, t) in enumerate(tabs.items()):
            top = max_amplitude_mm(t)
            a = np.round(np.arange(0.5, top + 1e-9, 0.1), 3)
            curves[i] = equivalent_conicity(t, a)
            conicity_plot(curves[i], ax=axes[1])
            axes[1].lines[-1].set_label(f"{PAIR} 1:{i}")
            axes[1].lines[-1].set_color(f"C{k}")
            for aa, tt in zip(a, curves[i].tan_gamma_e, strict=True):
                csv_rows.append({"inclination": i, "amplitude_mm": float(aa),
                                 "tan_gamma_e": float(tt)})
        axes[1].axhline(r.params["conicity"], color="0.5", lw=0.8, ls="--",
                        label=f"report λ = {r.params['conicity']:g}")
        axes[1].set_ylim(0, 1.05 * max(float(c.tan_gamma_e.max()) for c in curves.values()))
        axes[1].legend(fontsize=8)
        axes[1].set_title(f"{PAIR}, EN 15302 method")
        inside = np.abs(e1.tan_gamma_e - np.interp(a_e1, case.amplitude_mm, case.tan_gamma_e))
        band = np.interp(a_e1, case.amplitude_mm, case.upper - case.tan_gamma_e)
        c3 = float(curves[40].at(3.0))
        r.set_head("beyond_contact_conicity_3mm", c3)
        txt = (f"<p>Left: the check of the method, EN 15302's reference case E1 (UIC 519 wheel "
               f"A on rail A, 920 mm wheels) computed from its profiles, against the standard's "
               f"reference curve and tolerance band: {int(np.sum(inside <= band + 1e-12))} of "
               f"{a_e1.size} amplitudes inside (docs/contact.md lists all nine cases). Right: "
               f"S1002 on 60E1 at three inclinations. At 1:40 and 3 mm tan γe = {c3:.3f}, "
               f"{c3 / r.params['conicity']:.1f} times the report's λ; at small amplitudes the "
               f"jump at 0.235 mm makes it larger still, near the flange it rises again.</p>")
        return (txt + r.save(axes[0].figure, "beyond-contact-conicity", "Equivalent conicity "
                             "against amplitude: EN 15302 case E1 in its band; S1002 on 60E1.")
                + r.csv_text("beyond-contact-conicity", csv_text(
                    csv_rows, ["inclination", "amplitude_mm", "tan_gamma_e"])))

    r.add(CONTACT_SECTION, "beyond-contact-conicity", "Equivalent conicity λeq(ŷ) against "
          "the EN 15302 reference band", conicity)

    def creep():
        from ..contact import hertz_contact, linearise

        t = tables()[40]
        lin = linearise(t, r.consist(n), amplitude_mm=AMPLITUDE_MM)
        r.results["contact-lin"] = lin
        k0 = int(np.argmin(np.abs(t.y_mm)))
        groups: dict = {}
        for i, q in enumerate(lin.wheel_load_n):
            groups.setdefault(float(f"{q:.9g}"), []).append(i)
        rows, csv_rows = [], []
        for q, idx in sorted(groups.items()):
            i = idx[0]
            h = hertz_contact(t, q, young_pa=lin.young_pa, poisson=lin.poisson)
            names = ", ".join(lin.trucks[j] for j in idx) if len(idx) <= 3 else \
                f"{len(idx)} trucks"
            rows.append((html.escape(names), fmt_value(1e-3 * q, ".1f"),
                         fmt_value(1e-3 * lin.axle_load_n[i], ".1f"),
                         fmt_value(float(h.a_mm[k0]), ".2f"), fmt_value(float(h.b_mm[k0]), ".2f"),
                         fmt_value(1e-6 * float(h.p0_pa[k0]), ".0f"),
                         fmt_value(lin.a_over_b[i], ".2f"),
                         fmt_value(lin.f11_n[i], ".4g"), fmt_value(lin.f12_nm[i], ".4g"),
                         fmt_value(lin.f22_nm2[i], ".4g"), fmt_value(lin.f33_n[i], ".4g")))
            csv_rows.append({"trucks": names, "wheel_load_n": q,
                             "w_app_n": float(lin.axle_load_n[i]),
                             "a_mm_centred": float(h.a_mm[k0]), "b_mm_centred": float(h.b_mm[k0]),
                             "p0_pa_centred": float(h.p0_pa[k0]),
                             "a_over_b_mean": float(lin.a_over_b[i]),
                             "f11_n": float(lin.f11_n[i]), "f12_nm": float(lin.f12_nm[i]),
                             "f22_nm2": float(lin.f22_nm2[i]), "f33_n": float(lin.f33_n[i])})
        p = r.params
        rows.append(("report, Table 2-2", "–", f"{1e-3 * p['w_app']:.0f} (W_A; end "
                     f"{1e-3 * p['w_app_end']:.1f})", "–", "–", "–", "–",
                     fmt_value(p["f11"], ".4g"), fmt_value(p["f12"], ".4g"),
                     fmt_value(p["f22"], ".4g"), fmt_value(p["f33"], ".4g")))
        inner = int(np.argmax(lin.wheel_load_n))
        q = float(lin.wheel_load_n[inner])
        q11 = q * (p["f11"] / lin.f11_n[inner]) ** 1.5
        q33 = q * (p["f33"] / lin.f33_n[inner]) ** 1.5
        txt = (f"<p>Hertz ellipses of the centred wheelset (semi-axes a rolling, b lateral; "
               f"E = {lin.young_pa / 1e9:.1f} GPa, ν = {lin.poisson:g}) and Kalker's creep "
               f"coefficients per wheel, averaged over the {AMPLITUDE_MM:g} mm motion and both "
               f"wheels as the model takes them, at the static wheel loads counted from the "
               f"masses of the {n}-car consist (contact.static_loads); w_app is the static "
               f"axle load on the rails, the sum over both wheels that eq. 2-5 uses "
               f"(docs/modelling.md, \"The applied load W_app\"). The report's f11 and f33 are "
               f"this pair's at wheel loads of {1e-3 * q11:.0f} and {1e-3 * q33:.0f} kN "
               f"(f ∝ Q^(2/3) at fixed curvatures), against the {1e-3 * q:.0f} kN its masses "
               f"give: about half of Kalker's, the kind of reduction often applied to Kalker's "
               f"coefficients, which the report does not state; its f12 and f22 = 0 are not "
               f"Kalker's (docs/creep.md).</p>")
        return (txt + r.table(["trucks", "Q (kN)", "w_app (kN)", "a (mm)", "b (mm)",
                               "p0 (MPa)", "a/b (mean)", "f11 (N)", "f12 (N m)", "f22 (N m²)",
                               "f33 (N)"], rows)
                + r.csv_text("beyond-contact-creep", csv_text(csv_rows)))

    r.add(CONTACT_SECTION, "beyond-contact-creep", "Hertz ellipses and creep coefficients at "
          "the static wheel loads, beside Table 2-2", creep)

    def critical():
        from ..contact import conical_wheel, contact_geometry, linearise, standard_profile

        consist = r.consist(n)
        rail = standard_profile("60E1")
        lins = {i: linearise(t, consist, amplitude_mm=AMPLITUDE_MM)
                for i, t in tables().items()}
        changes = []
        for lin in lins.values():
            geom = {k: lin.keys[k] for k in ("conicity", "gamma", "delta", "delta0", "r0")}
            changes += [{"conicity": lin.conicity}, geom, dict(lin.keys)]
        cones = {}
        for lam, _ in TABLE_2_3:
            t = contact_geometry(conical_wheel(lam), rail, inclination=1 / 40)
            cones[lam] = lin = linearise(t, consist, amplitude_mm=AMPLITUDE_MM)
            geom = {k: lin.keys[k] for k in ("gamma", "delta", "delta0")}
            changes += [{"conicity": lam}, {"conicity": lam, **geom}, dict(lin.keys)]
        res = _speeds(r, n, changes)
        rows, csv_rows = [], []
        for k, (i, lin) in enumerate(lins.items()):
            a, b, c = res[3 * k:3 * k + 3]
            rows.append((f"{PAIR} 1:{i}", fmt_value(lin.conicity, ".4f"),
                         fmt_value(float(lin.gamma[0]), ".4f"),
                         fmt_value(float(lin.delta[0]), ".3f"), fmt_value(lin.delta0, ".4f"),
                         fmt_value(lin.r0_m, ".4f"), "–", _v(a), _v(b), _v(c),
                         html.escape(c["largest_element"] or "–")))
            if i == 40:
                r.set_head("beyond_contact_critical_kmh", c["critical_speed_kmh"]
                           if c["outcome"] in ("critical", "restabilises") else None)
            csv_rows.append({"case": f"{PAIR}/{i}", "conicity": lin.conicity,
                             "gamma": float(lin.gamma[0]), "delta": float(lin.delta[0]),
                             "report_kmh": None, "lambda_only_kmh": a["critical_speed_kmh"],
                             "geometry_kmh": b["critical_speed_kmh"],
                             "all_kmh": c["critical_speed_kmh"], "outcome_all": c["outcome"]})
        off = 3 * len(lins)
        for k, (lam, rep) in enumerate(TABLE_2_3):
            a, b, c = res[off + 3 * k:off + 3 * k + 3]
            lin = cones[lam]
            rows.append((f"cone λ = {lam:g} on 60E1", fmt_value(lam, ".3f"),
                         fmt_value(float(lin.gamma[0]), ".4f"), "0", fmt_value(lin.delta0, ".4f"),
                         fmt_value(lin.r0_m, ".4f"), fmt_value(rep, ".0f") if n == 10 else "–",
                         _v(a), _v(b), _v(c), html.escape(c["largest_element"] or "–")))
            csv_rows.append({"case": f"cone {lam:g}", "conicity": lam,
                             "gamma": float(lin.gamma[0]), "delta": 0.0,
                             "report_kmh": rep if n == 10 else None,
                             "lambda_only_kmh": a["critical_speed_kmh"],
                             "geometry_kmh": b["critical_speed_kmh"],
                             "all_kmh": c["critical_speed_kmh"], "outcome_all": c["outcome"]})
        p = r.params
        txt = (f"<p>{n} cars. The first three rows: S1002 on 60E1 linearised at "
               f"{AMPLITUDE_MM:g} mm (contact.linearise): the critical speed with only λ taken "
               f"from the contact (Γ = Δ = {p['gamma']:g}, typed creep and loads), with the "
               f"contact's Γ, Δ, δ0 and r0 as well, and with every key (creep coefficients of "
               f"Hertz and Kalker at each truck's static wheel load, w_app from the masses). "
               f"The other rows: the report's Table 2-3 conicities as the report's own wheel, a "
               f"cone (on the 60E1 head, so that Hertz applies), with the report's Γ = Δ = "
               f"{p['delta']:g}, with the cone's own Γ = λ a/e, Δ = 0, δ0 = atan λ, and with "
               f"Hertz creep and masses as well. A cone's Δ is 0, not the report's 0.025; a real "
               f"contact's Δ is tens (its contact angle changes quickly across the tread), "
               f"which raises the gravitational stiffness W(Δ+Γ)/a and the spin creep. Nothing "
               f"was tuned: docs/validation.md explains the differences.</p>")
        return (txt + r.table(["contact", "λ", "Γ", "Δ", "δ0 (rad)", "r0 (m)",
                               "report (km/h)", "λ only (km/h)", "+ Γ, Δ, δ0, r0 (km/h)",
                               "+ creep, loads (km/h)", "largest element"], rows)
                + r.csv_text("beyond-contact-critical", csv_text(csv_rows)))

    r.add(CONTACT_SECTION, "beyond-contact-critical", "Critical speed with the linearised "
          "parameters; Table 2-3 beside the cone's Γ, Δ and Hertz creep", critical)

    def hunting():
        from ..contact.linearise import max_amplitude_mm
        from ..models.factory import ModelPoint
        from ..studies.hunting import default_amplitudes, quasi_linear_hunting

        t = tables()[40]
        amps = default_amplitudes(max_amplitude_mm(t), 8 if r.quick else 20)
        res = quasi_linear_hunting(t, ModelPoint(r.params, n_cars=n), amps, vmin_kmh=r.vmin,
                                   vmax_kmh=r.vmax, n_jobs=r.n_jobs)
        r.results["contact-hunting"] = res
        low = res.lowest_critical_speed_kmh
        r.set_head("beyond_hunting_lowest_kmh", None if res.lowest_is_upper_bound else low)
        cp = res.plot()
        rows = [(fmt_value(a, ".3f"), fmt_value(lam, ".4f"), fmt_value(g, ".4f"),
                 fmt_value(d, ".2f"), fmt_value(v, ".1f"), fmt_value(f, ".3f"),
                 html.escape(el or "–"), html.escape(o))
                for a, lam, g, d, v, f, el, o in zip(
                    res.amplitude_mm, res.tan_gamma_e, res.gamma, res.delta,
                    res.critical_speed_kmh, res.frequency_hz, res.largest_element, res.outcome,
                    strict=True)]
        csv_rows = [{"amplitude_mm": float(a), "tan_gamma_e": float(lam), "gamma": float(g),
                     "delta": float(d), "critical_speed_kmh": float(v), "outcome": o}
                    for a, lam, g, d, v, o in zip(res.amplitude_mm, res.tan_gamma_e, res.gamma,
                                                  res.delta, res.critical_speed_kmh,
                                                  res.outcome, strict=True)]
        notes = "".join(f"<li>{html.escape(x)}</li>" for x in res.notes)
        txt = (f"<p>Quasi-linear hunting of the {n}-car consist on {PAIR} at 1:40: at each "
               f"amplitude of the wheelsets' lateral motion the contact is linearised (λeq, Γ, "
               f"Δ, the creep coefficients at the static loads) and the critical speed of the "
               f"equivalent linear consist searched; the curve estimates the branch of limit "
               f"cycles of the nonlinear consist. Reading: {html.escape(res.reading())}. "
               f"A critical speed that falls with amplitude means a subcritical Hopf "
               f"bifurcation: a disturbance large enough starts hunting below the linear "
               f"critical speed. The amplitudes stop at flange contact "
               f"({fmt_value(res.flange_contact_mm, '.2f')} mm), beyond which the tread "
               f"linearisation does not hold; a nonlinear simulation (issue 24) is the check "
               f"of this estimate.</p><ul>{notes}</ul>")
        return (txt + r.save(cp.figure, "beyond-contact-hunting", "Quasi-linear hunting: "
                             "critical speed and equivalent conicity against amplitude.")
                + r.table(["A (mm)", "tan γe", "Γ", "Δ", "critical speed (km/h)", "f (Hz)",
                           "largest element", "outcome"], rows)
                + r.csv_text("beyond-contact-hunting", csv_text(csv_rows)))

    r.add(CONTACT_SECTION, "beyond-contact-hunting", f"Quasi-linear hunting on {PAIR} at 1:40",
          hunting)
