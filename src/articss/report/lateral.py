"""Chapter 2 of the report (lateral stability, §2.5), as report items.

Critical speed and mode, kinematic frequencies (Figures 2-10, 2-11), mode shapes (2-12,
2-20, 2-21), critical speed versus every parameter the report varies (2-13..2-19,
2-22..2-25), Table 2-3, wheelset and truck mass, 5 versus 10 cars, a mixed (TGV-like)
consist, the speed locus and a sensitivity tornado.
"""

from __future__ import annotations

import html
import math

import numpy as np

from ..calibration.report_values import REPORT_VALUES
from .page import badge, describe_element, fmt_value, source_name
from .runner import Report, ReportError

__all__ = ["add_lateral_items"]

# Statements of the report on figures without numbers (quoted beside articss's values).
_STATEMENTS = {
    "fig-2-13": "Decreasing k_sy from nominal slightly raises V_c, with a maximum near "
                "2.57e4 N/m; increasing it past nominal lowers V_c.",
    "fig-2-14": "The influence of lateral damping is more pronounced than that of the "
                "stiffness. A decrease in damping increases the critical speed.",
    "fig-2-15": "Increase in yaw stiffness increases the critical speed. Zero stiffness lowers "
                "the frequency ... but only lowers the critical speed slightly (291 km/h).",
    "fig-2-16": "Removal of the yaw dampers reduces the critical speed (256 km/h) but an "
                "increase in yaw damping increases it to a point past which it decreases.",
    "fig-2-17": "Results were found to be fairly insensitive to the inter-body roll "
                "connection.",
    "fig-2-18": "Yaw damping [between cars] has the opposite effect [to yaw stiffness], an "
                "increase ... increasing the critical speed (the text then states the "
                "reverse; overall 'fairly insensitive').",
    "fig-2-19": "Lower conicities below nominal lower V_c; V_c rises with conicity up to 0.035 "
                "and decreases above (low-conicity instability, Table 2-3).",
    "fig-2-22": "A range of optimum primary lateral stiffness exists, below and above which "
                "the critical speed is lowered.",
    "fig-2-23": "Influence of the primary lateral damping shown; no statement on its "
                "direction.",
    "fig-2-24": "A stiffer primary suspension increases the critical speed to a point past "
                "which it may begin to drop (chapter 4).",
    "fig-2-25": "Influence of the longitudinal primary damping shown; no statement on its "
                "direction.",
}


def _geom(lo, hi, n):
    return list(np.geomspace(lo, hi, n))


# (id, key, linked keys, title, x label, full grid, quick grid, log x)
_SWEEPS = (
    ("fig-2-13", "k_sy", (), "Critical speed versus joint-truck lateral stiffness",
     "k_sy (N/m)", _geom(5e3, 2e6, 18) + [2.57e4], [1e4, 2.57e4, 1e6], True),
    ("fig-2-14", "c_sy", (), "Critical speed versus joint-to-truck lateral damping",
     "c_sy (N s/m)", _geom(5e3, 5e5, 16) + [3.92e4], [2e4, 2e5], True),
    ("fig-2-15", "k_jtm", ("k_jtf",), "Critical speed versus car-to-truck yaw stiffness",
     "k_jtm = k_jtf (N m/rad)", [0.0] + _geom(1e4, 3e6, 15), [0.0, 1e6], True),
    ("fig-2-16", "c_jtm", ("c_jtf",), "Critical speed versus car-to-truck yaw damping",
     "c_jtm = c_jtf (N m s/rad)", [0.0] + _geom(2e4, 3e6, 15), [0.0, 1e6], True),
    ("fig-2-17", "k_cx", (), "Critical speed versus car-to-car roll stiffness",
     "k_cx (N m/rad)", [0.0] + _geom(1e4, 1e7, 12), [1e5, 1e6], True),
    ("fig-2-18", "c_cz", (), "Critical speed versus car-to-car yaw damping",
     "c_cz (N m s/rad)", [0.0] + _geom(1e4, 1e7, 12), [1e5, 1e6], True),
    ("fig-2-19", "conicity", (), "Critical speed versus conicity", "conicity (-)",
     list(np.round(np.arange(0.010, 0.0651, 0.0025), 4)), [0.015, 0.025, 0.035, 0.045, 0.055],
     False),
    ("fig-2-22", "k_py", (), "Critical speed versus lateral primary stiffness",
     "k_py (N/m)", _geom(3e5, 4e7, 16), [1e6, 1.5e7], True),
    ("fig-2-23", "c_py", (), "Critical speed versus lateral primary damping",
     "c_py (N s/m)", [0.0] + _geom(2.5e3, 2.5e5, 13), [0.0, 1e5], True),
    ("fig-2-24", "k_px", (), "Critical speed versus longitudinal primary stiffness",
     "k_px (N/m)", _geom(1e6, 5e7, 16), [2e6, 2e7], True),
    ("fig-2-25", "c_px", (), "Critical speed versus longitudinal primary damping",
     "c_px (N s/m)", [0.0] + _geom(2.5e3, 2.5e5, 13), [0.0, 1e5], True),
)

_TABLE_CONICITIES = (0.015, 0.025, 0.035, 0.045, 0.055)
_YAW_ALL = ("k_jtf", "c_jtm", "c_jtf")


def add_lateral_items(r) -> None:  # noqa: C901 - a flat list of items reads best
    """Add the lateral items (report chapter 2, §2.5) to a run, in page order.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method and their critical-speed points
        planned with ``plan`` (computed by the ``studies`` item in one batch).
    """
    from ..checks import KMH
    from ..models.factory import ModelPoint
    from ..models.kinematics import kinematic_curves, truck_kinematics
    from ..models.lateral import lateral_model
    from ..plotting import stability as plotting
    from ..plotting.figures import axes_grid
    from ..stability.modal import modes
    from ..stability.search import critical_speed

    p = r.params
    base = REPORT_VALUES["baseline"]
    r.head("critical_speed_kmh", f"Critical speed, {r.n} cars", "km/h",
           base["critical_speed_kmh"])
    r.head("critical_frequency_hz", "Frequency of the critical mode", "Hz", base["frequency_hz"],
           ".3f")
    r.head("critical_largest_element", "Largest element of the critical mode", "",
           base["largest_element"])
    r.head("kinematic_wheelset_hz", "Wheelset kinematic frequency at V_c (eq. 2-28)", "Hz",
           base["kinematic_wheelset_hz"], ".2f")
    r.head("kinematic_truck_hz", "Truck kinematic frequency at V_c (eq. 2-29)", "Hz",
           base["kinematic_truck_hz"], ".2f")

    def baseline():
        consist = r.consist()
        model = lateral_model(consist)
        # The headline uses critical_speed's defaults (not the quick range), so that it equals
        # articss.critical_speed(articss.lateral_model(articss.articulated(n))) exactly.
        res = critical_speed(model)
        if res.speed_kmh is None:
            raise ValueError(f"baseline is {res.message}")
        r.results["baseline"] = (consist, model, res)
        # Each truck's own values, as the model reads them (per-element overrides); the
        # headline is the leading truck's.
        kin = truck_kinematics(consist, res.speed_kmh * KMH)
        fw, ft = kin[0].wheelset_hz, kin[0].truck_hz
        differ = len({(k.wheelset_hz, k.truck_hz) for k in kin}) > 1
        lead = ", leading truck" if differ else ""
        r.set_head("critical_speed_kmh", res.speed_kmh)
        r.set_head("critical_frequency_hz", res.frequency_hz)
        r.set_head("critical_largest_element", res.largest_element)
        r.set_head("kinematic_wheelset_hz", fw)
        r.set_head("kinematic_truck_hz", ft)
        rows = [
            ("critical speed (km/h)", fmt_value(res.speed_kmh, ".1f"),
             fmt_value(base["critical_speed_kmh"], ".0f"),
             badge(res.speed_kmh, base["critical_speed_kmh"])),
            ("frequency (Hz)", fmt_value(res.frequency_hz, ".3f"),
             fmt_value(base["frequency_hz"], ".3f"), badge(res.frequency_hz, base["frequency_hz"])),
            ("largest element", f"{res.largest_element} ({describe_element(res.largest_element)})",
             base["largest_element"], ""),
            ("damping ratio at V_c", fmt_value(res.damping_ratio, ".1e"), "0", ""),
            (f"wheelset kinematic frequency at V_c (Hz{lead})", fmt_value(fw, ".2f"),
             fmt_value(base["kinematic_wheelset_hz"], ".2f"),
             badge(fw, base["kinematic_wheelset_hz"])),
            (f"truck kinematic frequency at V_c (Hz{lead})", fmt_value(ft, ".2f"),
             fmt_value(base["kinematic_truck_hz"], ".2f"), badge(ft, base["kinematic_truck_hz"])),
            *([("kinematic frequencies by truck, wheelset / truck (Hz)", html.escape("; ".join(
                f"{k.name} {k.wheelset_hz:.2f} / {k.truck_hz:.2f}" for k in kin)), "–", "")]
              if differ else []),
            ("unstable ranges (km/h)", html.escape(", ".join(
                f"{lo:.1f}–" + (f"{hi:.1f}" if hi is not None else f"{res.vmax_kmh:g} (end of "
                                 "search)") for lo, hi in res.unstable_ranges_kmh) or "none"),
             "–", ""),
        ]
        body = (f"<p>{html.escape(consist.describe())}, {model.n_dof} DOF, parameters "
                f"<code>{html.escape(source_name(p.source))}</code>.</p>")
        body += r.table(["quantity", "articss", "report §2.5.1", "difference"], rows)
        return body + r.csv("critical", ["quantity", "value"],
                            [("critical_speed_kmh", res.speed_kmh),
                             ("frequency_hz", res.frequency_hz),
                             ("damping_ratio", res.damping_ratio),
                             ("largest_element", res.largest_element),
                             ("kinematic_wheelset_hz", fw), ("kinematic_truck_hz", ft)])

    r.add("lateral", "critical", "Critical speed and critical mode (§2.5.1)", baseline)
    r.add("lateral", "studies", "Critical-speed studies (one parallel batch)", r.run_batch)

    def kinematic(kind, fid, fig_no, ref_hz):
        def fn():
            consist, model, res = r.need("baseline")
            cplt = kinematic_curves(p, kind=kind).plot(
                reference=([res.speed_kmh], [ref_hz]),
                reference_label=f"report: {ref_hz} Hz at {base['critical_speed_kmh']:.0f} km/h",
                marks={"articss V_c": res.speed_kmh},
                title=f"Figure {fig_no}: kinematic frequency of a free {kind}")
            fig = cplt.figure
            eq = 28 if kind == "wheelset" else 29
            return r.save(fig, fid, f"Figure {fig_no}. Kinematic frequency of a free {kind} "
                          f"(eq. 2-{eq}, r0 = {p.r0} m, a = {p.a} m) versus speed, one line "
                          "per conicity; cross: the report's value at its critical speed; "
                          "dotted line: articss's critical speed.")
        return fn

    r.add("lateral", "fig-2-10", "Figure 2-10: wheelset kinematic frequency",
          kinematic("wheelset", "fig-2-10", "2-10", base["kinematic_wheelset_hz"]))
    r.add("lateral", "fig-2-11", "Figure 2-11: truck kinematic frequency",
          kinematic("truck", "fig-2-11", "2-11", base["kinematic_truck_hz"]))

    # The critical-speed studies: all through studies.sweep (parallel).
    for fid, key, linked, title, xlabel, full, quick, logx in _SWEEPS:
        r.add("lateral", fid, f"Figure {fid[4:]}: {title}",
              _sweep_item(r, fid, key, linked, title, xlabel, full, quick, logx))

    def table_2_3():
        tab = r.need("fig-2-19")
        rows, csvrows = [], []
        for lam, (rv, rel, rf) in REPORT_VALUES["table_2_3"].items():
            i = int(np.argmin(np.abs(tab["conicity"] - lam)))
            if abs(tab["conicity"][i] - lam) > 1e-9:
                raise ReportError(f"conicity {lam} missing from the sweep")
            v, f, el = (float(tab["critical_speed_kmh"][i]), float(tab["frequency_hz"][i]),
                        str(tab["largest_element"][i]))
            key = f"conicity_{lam:g}_kmh"
            r.set_head(key, None if math.isnan(v) else v)
            rows.append((f"{lam:g}", fmt_value(v, ".1f"), f"{rv:.0f}", badge(v, rv),
                         fmt_value(f, ".2f"), f"{rf:.2f}", badge(f, rf),
                         f"{el} ({describe_element(el)})", rel))
            csvrows.append((lam, v, rv, f, rf, el, rel))
        body = r.table(["conicity", "V_c articss (km/h)", "V_c report", "diff",
                        "f articss (Hz)", "f report", "diff", "largest element articss",
                        "largest element report"], rows)
        return body + r.csv("table-2-3", ["conicity", "critical_speed_kmh", "report_kmh",
                                          "frequency_hz", "report_hz", "largest_element",
                                          "report_largest_element"], csvrows)

    for lam in _TABLE_CONICITIES:
        r.head(f"conicity_{lam:g}_kmh", f"Table 2-3: V_c at conicity {lam:g}", "km/h",
               REPORT_VALUES["table_2_3"][lam][0])
    r.add("lateral", "table-2-3", "Table 2-3: influence of conicity on stability", table_2_3)

    def shapes(fid, lam, fig_no, note):
        def fn():
            if abs(lam - p.conicity) < 1e-12:
                consist, model, res = r.need("baseline")
                mode, v = res.mode, res.speed_kmh
            else:
                tab = r.need("fig-2-19")
                i = int(np.argmin(np.abs(tab["conicity"] - lam)))
                v = float(tab["critical_speed_kmh"][i])
                if math.isnan(v):
                    raise ValueError(f"stable up to {r.vmax} km/h at conicity {lam}")
                model = ModelPoint(p, r.n).replace(conicity=lam).model()
                consist = model.consist
                # The critical mode is the rightmost eigenvalue at V_c: one eigen-solve.
                mode = max(modes(model, v * KMH).modes, key=lambda m: m.eigenvalue.real)
            cplt = plotting.mode_shape_plot(
                mode, consist=consist, title=f"Figure {fig_no}: least damped mode, conicity "
                f"{lam:g}, {v:.1f} km/h, {mode.frequency_hz:.3f} Hz")
            fig = cplt.figure
            rv, rel, rf = REPORT_VALUES["table_2_3"][lam]
            rows = [("frequency (Hz)", fmt_value(mode.frequency_hz, ".3f"), f"{rf}",
                     badge(mode.frequency_hz, rf)),
                    ("largest element", f"{mode.largest_element} "
                     f"({describe_element(mode.largest_element)})", rel, "")]
            csvrows = [(ll, complex(mode.shape[k]).real, complex(mode.shape[k]).imag)
                       for k, ll in enumerate(mode.labels)]
            return (r.save(fig, fid, f"Figure {fig_no}. {note}")
                    + r.table(["quantity", "articss", "report", "diff"], rows)
                    + r.csv(fid, ["coordinate", "real", "imag"], csvrows))
        return fn

    r.add("lateral", "fig-2-12", "Figure 2-12: mode shape, nominal parameters",
          shapes("fig-2-12", 0.025, "2-12", "Report: largest element the tenth truck; in-phase "
                 "motion at the front, out-of-phase trucks and joints in the middle."))
    r.add("lateral", "fig-2-20", "Figure 2-20: mode shape, conicity 0.055",
          shapes("fig-2-20", 0.055, "2-20", "Report caption: conicity 0.055 (the text "
                 "describes this figure as the low-conicity wave; captions of 2-20 and 2-21 "
                 "appear swapped). Report: fully developed hunting of one truck (11th)."))
    r.add("lateral", "fig-2-21", "Figure 2-21: mode shape, conicity 0.015",
          shapes("fig-2-21", 0.015, "2-21", "Report caption: conicity 0.015; text: a "
                 "wave-like motion, small at the front and large at the rear of the train."))

    yaw = REPORT_VALUES["yaw"]
    r.head("yaw_zero_stiffness_kmh", "V_c without yaw stiffness (k_jtm = k_jtf = 0)", "km/h",
           yaw["zero_stiffness_kmh"])
    r.head("yaw_zero_damping_kmh", "V_c without yaw dampers (c_jtm = c_jtf = 0)", "km/h",
           yaw["zero_damping_kmh"])
    r.head("yaw_zero_both_kmh", "V_c without yaw stiffness and dampers", "km/h",
           yaw["zero_both_kmh"])

    def yaw_both():
        k15, k16 = r.need("fig-2-15"), r.need("fig-2-16")
        vs = float(k15["critical_speed_kmh"][np.argmin(np.abs(k15["k_jtm"]))])
        vd = float(k16["critical_speed_kmh"][np.argmin(np.abs(k16["c_jtm"]))])
        vb = _nan_none(r.sweep("k_jtm", [0.0], linked=_YAW_ALL)["critical_speed_kmh"][0])
        r.set_head("yaw_zero_stiffness_kmh", vs)
        r.set_head("yaw_zero_damping_kmh", vd)
        r.set_head("yaw_zero_both_kmh", vb)
        rows = [("yaw stiffness removed", fmt_value(vs, ".1f"), f"{yaw['zero_stiffness_kmh']:.0f}",
                 badge(vs, yaw["zero_stiffness_kmh"])),
                ("yaw dampers removed", fmt_value(vd, ".1f"), f"{yaw['zero_damping_kmh']:.0f}",
                 badge(vd, yaw["zero_damping_kmh"])),
                ("both removed", fmt_value(vb, ".1f"), f"{yaw['zero_both_kmh']:.0f}",
                 badge(vb, yaw["zero_both_kmh"]))]
        return (r.table(["car-to-truck yaw connection", "V_c articss (km/h)",
                         "V_c report (km/h)", "diff"], rows)
                + r.csv("yaw-removed", ["case", "critical_speed_kmh", "report_kmh"],
                        [("no_stiffness", vs, yaw["zero_stiffness_kmh"]),
                         ("no_damping", vd, yaw["zero_damping_kmh"]),
                         ("neither", vb, yaw["zero_both_kmh"])]))

    r.plan("k_jtm", [0.0], linked=_YAW_ALL)
    r.add("lateral", "yaw-removed", "Yaw stiffness and dampers removed (§2.5.2.1)", yaw_both)

    ms = REPORT_VALUES["masses"]
    r.head("m_w_1000_kmh", "V_c with 1000 kg wheelsets", "km/h", ms["m_w_1000_kmh"])

    mw = ([1000.0, 1500.0, 2000.0, 2500.0] if not r.quick else [1000.0, 2000.0]) + [p.m_w]
    mt = ([2500.0, 3750.0, 5000.0, 6250.0] if not r.quick else [2500.0, 5000.0]) + [p.m_t]
    r.plan("m_w", mw)
    r.plan("m_t", mt)

    def masses():
        tw = r.sweep("m_w", mw)
        tt = r.sweep("m_t", mt)
        r.results["masses"] = (tw, tt)
        axes = axes_grid(None, 1, 2, figsize=(10, 4), constrained_layout=True)[0]
        plotting.critical_speed_study_plot(tw["m_w"], tw["critical_speed_kmh"], "m_w (kg)",
                                           ax=axes[0], reference=([2000.0, 1000.0],
                                                                  [ms["m_w_2000_kmh"],
                                                                   ms["m_w_1000_kmh"]]),
                                           title="wheelset mass")
        fig = plotting.critical_speed_study_plot(tt["m_t"], tt["critical_speed_kmh"],
                                                 "m_t (kg)", ax=axes[1],
                                                 title="truck frame mass").figure
        i1 = int(np.argmin(np.abs(tw["m_w"] - 1000.0)))
        v1 = float(tw["critical_speed_kmh"][i1])
        r.set_head("m_w_1000_kmh", v1)
        rows = [("m_w = 1000 kg", fmt_value(v1, ".1f"), f"{ms['m_w_1000_kmh']:.0f}",
                 badge(v1, ms["m_w_1000_kmh"])),
                ("m_t reduced", fmt_value(float(tt["critical_speed_kmh"][0]), ".1f") +
                 f" at {tt['m_t'][0]:.0f} kg",
                 "'reducing the weight of the truck frame increases the critical speed'", "")]
        csvrows = ([("m_w", a, b) for a, b in zip(tw["m_w"], tw["critical_speed_kmh"],
                                                 strict=True)]
                   + [("m_t", a, b) for a, b in zip(tt["m_t"], tt["critical_speed_kmh"],
                                                   strict=True)])
        return (r.save(fig, "masses", "Critical speed versus wheelset and truck frame mass "
                       "(§2.5.3; the report has no figure).")
                + r.table(["case", "V_c articss (km/h)", "report", "diff"], rows)
                + r.csv("masses", ["key", "value", "critical_speed_kmh"], csvrows))

    r.add("lateral", "masses", "Wheelset and truck frame mass (§2.5.3)", masses)

    other = 5 if r.n != 5 else 10
    r.head("other_cars_kmh", f"V_c with {other} cars (report: almost the same)", "km/h",
           None)

    lams5 = list(_TABLE_CONICITIES) if not r.quick else [0.015, 0.025, 0.055]
    r.plan("conicity", lams5, n_cars=other)

    def cars_5_10():
        tab10 = r.need("fig-2-19")
        tab5 = r.sweep("conicity", lams5, n_cars=other)
        i = int(np.argmin(np.abs(tab5["conicity"] - p.conicity)))
        r.set_head("other_cars_kmh", _nan_none(tab5["critical_speed_kmh"][i]))
        cplt = plotting.critical_speed_study_plot(tab10["conicity"], tab10["critical_speed_kmh"],
                                                  "conicity (-)", label=f"{r.n} cars")
        rt = REPORT_VALUES["table_2_3"]
        fig = plotting.critical_speed_study_plot(
            tab5["conicity"], tab5["critical_speed_kmh"], "conicity (-)",
            ax=cplt.axes[0, 0], label=f"{other} cars", fmt="s--",
            reference=(list(rt), [v[0] for v in rt.values()]),
            reference_label="report, 10 cars").figure
        rows = []
        for k, lam in enumerate(tab5["conicity"]):
            j = int(np.argmin(np.abs(tab10["conicity"] - lam)))
            a, b = float(tab10["critical_speed_kmh"][j]), float(tab5["critical_speed_kmh"][k])
            rows.append((f"{lam:g}", fmt_value(a, ".1f"), fmt_value(b, ".1f"), badge(b, a)))
        return (r.save(fig, "cars-5-10", f"{other} versus {r.n} cars (§2.5.6). Report: 'the "
                       "critical speeds of the two consists were almost the same at any given "
                       "conicity'.")
                + r.table(["conicity", f"V_c {r.n} cars", f"V_c {other} cars",
                           f"{other} vs {r.n}"], rows)
                + r.csv("cars-5-10", ["conicity", f"critical_speed_{other}_cars_kmh"],
                        list(zip(tab5["conicity"], tab5["critical_speed_kmh"], strict=True))))

    r.add("lateral", "cars-5-10", f"{other} versus {r.n} cars (§2.5.6)", cars_5_10)

    r.head("mixed_kmh", "V_c of the mixed (TGV-like) consist (report: 'quite different')",
           "km/h", None)

    lams_m = list(_TABLE_CONICITIES) if not r.quick else [0.015, 0.055]
    r.plan("conicity", lams_m, blocks=r.mixed_blocks())

    def mixed_item():
        blocks = r.mixed_blocks()
        model = ModelPoint(p, blocks=blocks).model()
        consist = model.consist
        res = critical_speed(model, r.vmin, r.vmax)
        r.set_head("mixed_kmh", res.speed_kmh)
        tab = r.sweep("conicity", lams_m, blocks=blocks)
        tab10 = r.need("fig-2-19")
        axes = axes_grid(None, 1, 2, figsize=(12, 4), constrained_layout=True)[0]
        if res.mode is not None:
            plotting.mode_shape_plot(res.mode, ax=axes[0], consist=consist,
                                     title=f"mixed consist: critical mode, "
                                     f"{res.speed_kmh:.1f} km/h, {res.frequency_hz:.3f} Hz")
            axes[0].title.set_fontsize(9)  # beside a second panel
        plotting.critical_speed_study_plot(tab10["conicity"], tab10["critical_speed_kmh"],
                                           "conicity (-)", ax=axes[1],
                                           label=f"{r.n} articulated cars")
        cs = np.append(tab["conicity"], p.conicity)
        vs = np.append(tab["critical_speed_kmh"], np.nan if res.speed_kmh is None else
                       res.speed_kmh)
        order = np.argsort(cs)
        fig = plotting.critical_speed_study_plot(cs[order], vs[order], "conicity (-)",
                                                 ax=axes[1], fmt="s--",
                                                 label=" + ".join(map(str, blocks))).figure
        base_v = r.need("baseline")[2].speed_kmh
        rows = [("critical speed (km/h)", fmt_value(res.speed_kmh, ".1f"), fmt_value(base_v, ".1f"),
                 "'quite different from that of the ten car consist by itself'"),
                ("frequency (Hz)", fmt_value(res.frequency_hz, ".3f"),
                 fmt_value(r.need("baseline")[2].frequency_hz, ".3f"), ""),
                ("largest element", describe_element(res.largest_element),
                 describe_element(r.need("baseline")[2].largest_element), "")]
        return (f"<p>{html.escape(consist.describe())}, {model.n_dof} DOF "
                "(conventional vehicles: <code>[conventional]</code>, couplers: "
                "<code>[coupler]</code>, both assumed, see the parameter file).</p>"
                + r.save(fig, "mixed", "Left: critical mode shape of the mixed (TGV-like) "
                         "consist (wheelsets, trucks and joints as in the legend). Right: "
                         "critical speed versus conicity of the mixed consist and of the "
                         f"{r.n}-car articulated one.")
                + r.table(["quantity", "mixed", f"{r.n} articulated", "report"], rows)
                + r.csv("mixed", ["conicity", "critical_speed_kmh"],
                        list(zip(cs[order], vs[order], strict=True))))

    r.add("lateral", "mixed", "Mixed TGV-like consist beside the articulated one (§2.5.6)",
          mixed_item)

    def locus():
        from ..stability.locus import speed_locus

        consist, model, res = r.need("baseline")
        speeds = np.linspace(50.0, 450.0, 41 if r.quick else 121) * KMH
        loc = speed_locus(model, speeds)
        cplt = loc.plot(k=8)
        fig = cplt.figure
        fig.set_size_inches(8, 5)
        crit = loc.critical
        txt = ("<p>Crossing on the locus grid: "
               + (f"{crit.speed_kmh:.1f} km/h, {crit.frequency_hz:.3f} Hz" if crit else "none")
               + f" (bisected critical speed {res.speed_kmh:.1f} km/h).</p>")
        ld = loc.least_damped(4)
        rows = [(float(loc.speeds_kmh[i]), *ld.frequency_hz[i], *ld.damping_ratio[i])
                for i in range(len(loc.speeds))]
        return (r.save(fig, "locus", "Speed locus (root locus over speed): eigenvalues of the "
                       "8 least damped branches from 50 to 450 km/h (lines, starting at the "
                       "crosses), dots labelled with their speed in km/h (labels that would "
                       "overlap are left out), the critical eigenvalue circled in red.") + txt
                + r.csv("locus", ["speed_kmh"] + [f"f{j + 1}_hz" for j in range(4)]
                        + [f"zeta{j + 1}" for j in range(4)], rows))

    r.add("lateral", "locus", "Speed locus (eigenvalues over speed)", locus)

    def sensitivity():
        from ..stability.sensitivity import sensitivities

        consist, model, res = r.need("baseline")
        sens = sensitivities(consist, critical=res)
        cplt = plotting.tornado_plot(sens, top=15)
        fig = cplt.figure
        top = sens.items[:8]
        rows = [(s.key, fmt_value(s.value, ".4g"), html.escape(s.unit),
                 fmt_value(s.elasticity, "+.3f"), fmt_value(s.derivative_kmh, ".3g"))
                for s in top]
        note = ""
        if sens.margin_kmh is not None and sens.margin_kmh < 10:
            note = (f"<p class='note'>The next least stable mode is within "
                    f"~{sens.margin_kmh:.1f} km/h of the boundary: large parameter changes may "
                    "switch the critical mode (the curves above show kinks where they do).</p>")
        return (r.save(fig, "sensitivity", "Elasticity (p/V_c) dV_c/dp of the critical speed "
                       "from eigenvalue derivatives (not in the report).")
                + note + r.table(["key", "value", "unit", "elasticity", "dV_c/dp (km/h/unit)"],
                                 rows)
                + r.csv_text("sensitivity", sens.to_csv()))

    r.add("lateral", "sensitivity", "Critical-speed sensitivities (tornado)", sensitivity)


def _nan_none(v):
    v = float(v)
    return None if math.isnan(v) else v


def _sweep_item(r: Report, fid, key, linked, title, xlabel, full, quick, logx):
    p = r.params
    nominal = float(p[key])
    values = list(quick if r.quick else full) + [nominal]
    if key == "conicity":
        values += list(_TABLE_CONICITIES)
    r.plan(key, values, linked=linked)

    def fn():
        from ..plotting.stability import critical_speed_study_plot

        tab = r.sweep(key, values, linked=linked)
        r.results[fid] = tab
        x, v = tab[key], tab["critical_speed_kmh"]
        base = REPORT_VALUES["baseline"]["critical_speed_kmh"]
        refs = [(nominal, base)]
        if fid == "fig-2-15":
            refs.append((0.0, REPORT_VALUES["yaw"]["zero_stiffness_kmh"]))
        elif fid == "fig-2-16":
            refs.append((0.0, REPORT_VALUES["yaw"]["zero_damping_kmh"]))
        elif fid == "fig-2-19":
            refs = [(lam, vv[0]) for lam, vv in REPORT_VALUES["table_2_3"].items()]
        at_vmin = np.asarray(tab["unstable_at_vmin"], bool)
        marks = {"nominal": nominal}
        if fid == "fig-2-13":
            marks["report optimum 2.57e4 N/m"] = REPORT_VALUES["k_sy_optimum"]
        # Every outcome is visible: points stable up to vmax and points already unstable at
        # vmin (their V_c is below the searched range) get markers of their own.
        fig = critical_speed_study_plot(
            x, v, xlabel, reference=([a for a, _ in refs], [b for _, b in refs]), logx=logx,
            title=f"Figure {fid[4:]}: {title}", marks=marks, unstable_at_vmin=at_vmin,
            stable_throughout=tab["stable_throughout"],
            search_range_kmh=(r.vmin, r.vmax)).figure
        ok = ~np.isnan(v)
        i_nom = int(np.argmin(np.abs(x - nominal)))
        rows = [("V_c at nominal (km/h)", fmt_value(v[i_nom], ".1f"), f"{base:.0f}",
                 badge(v[i_nom], base))]
        if ok.any():
            j = int(np.nanargmax(v))
            rows.append(("maximum V_c over the grid", f"{v[j]:.1f} km/h at {x[j]:.4g}",
                         (f"optimum near {REPORT_VALUES['k_sy_optimum']:.3g} N/m"
                          if fid == "fig-2-13" else "–"), ""))
            rows.append(("V_c at lowest / highest value",
                         f"{fmt_value(v[0], '.1f')} / {fmt_value(v[-1], '.1f')} km/h", "–", ""))
        for xr, vr in refs[1:] if fid != "fig-2-19" else []:
            i0 = int(np.argmin(np.abs(x - xr)))
            rows.append((f"V_c at {xr:g}", fmt_value(v[i0], ".1f"), f"{vr:.0f}",
                         badge(v[i0], vr)))
        stable = int((~ok).sum())
        if stable:
            rows.append(("points stable throughout the search range",
                         f"{stable} (up to {r.vmax:g} km/h)", "", ""))
        if at_vmin.any():
            rows.append(("points already unstable at the lowest searched speed",
                         f"{int(at_vmin.sum())} (V_c below {r.vmin:g} km/h; shown at "
                         f"{r.vmin:g})", "", ""))
        body = r.save(fig, fid, f"Figure {fid[4:]}. Critical speed versus {xlabel}: "
                      "articss (line and points), the report's values (crosses), the nominal "
                      "value (dotted line).")
        body += f'<p class="statement">Report: “{html.escape(_STATEMENTS.get(fid, ""))}”</p>'
        body += r.table(["quantity", "articss", "report", "diff"], rows)
        cols = list(tab.columns)
        return body + r.csv(fid, cols, [[tab[c][i] for c in cols] for i in range(len(tab))])
    return fn
