"""Beyond the report: lateral ride (issue 10), and curving and arrangement (issue 15).

The report sizes the dampers on the critical speed alone; the ride items add the lateral ride
(:mod:`articss.design.lateral_ride`): the worst car's Wd-weighted lateral floor RMS at
300 km/h on ERRI low-level alignment (cross-level at rest), as a Pareto front over the yaw
and secondary lateral damping, and passive, LQR and H2 yaw actuators on both criteria.
Quick mode: a 3-car consist and a coarse grid.

The section "Beyond the report: curving and arrangement" (:data:`CURVING_SECTION`) holds the
report's future work: steady curving (:mod:`articss.report.curving_items`) and the
arrangement study (:mod:`articss.studies.arrangement`), one function per subsection in
:data:`CURVING_ARRANGEMENT_PARTS`, each calling ``r.add(CURVING_SECTION, ...)``. Quick mode:
consists of three or four bodies, two coupler models.
"""

from __future__ import annotations

import html

import numpy as np

from .curving_items import CURVING_SECTION, add_curving_items
from .page import describe_element, fmt_value

__all__ = ["add_beyond_items", "add_curving_arrangement_items", "add_arrangement_items",
           "CURVING_ARRANGEMENT_PARTS", "SECTION", "CURVING_SECTION"]

#: Section name of these items (their failures never set the exit status without --strict).
SECTION = "beyond"

# CURVING_SECTION (imported): the section of the curving and arrangement items (report future
# work, issue 15); its title is in articss.report.page.render_page.


def add_beyond_items(r) -> None:
    """Add the "beyond the report: lateral ride" items to a run.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method.
    """
    from ..checks import KMH

    V = 300.0 * KMH
    n = 3 if r.quick else r.n
    grid = ((4, 3) if r.quick else (7, 5))
    r.head("beyond_ride_rms", f"Worst-car Wd lateral floor RMS, 300 km/h, ERRI low alignment "
           f"({n} cars)", "m/s²", None, ".4f")
    r.head("beyond_h2_rms", "Same, H2 yaw control", "m/s²", None, ".4f")
    r.head("beyond_h2_critical_kmh", f"Critical speed with the fixed H2 controller ({n} cars)",
           "km/h", None, ".1f")

    def pareto():
        from ..design import lateral_ride_tradeoff

        c_yaw = np.geomspace(6e4, 1.2e6, grid[0])
        c_sy = np.geomspace(1e4, 1.6e5, grid[1])
        tr = lateral_ride_tradeoff(r.consist(n), c_yaw, c_sy, speed=V, vmin_kmh=r.vmin,
                                   vmax_kmh=r.vmax, n_jobs=r.n_jobs)
        r.results["beyond-pareto"] = tr
        r.set_head("beyond_ride_rms", tr.nominal["rms"])
        cp = tr.plot()
        rows = [(fmt_value(p["c_yaw"], ".3g"), fmt_value(p["c_sy"], ".3g"),
                 fmt_value(p["critical_kmh"], ".1f"), fmt_value(p["rms"], ".4f"))
                for p in tr.points()]
        nom = tr.nominal
        txt = (f"<p>{html.escape(r.consist(n).describe())}; grid {grid[0]} x {grid[1]}: "
               "c_jtm = c_jtf = c_yaw_end from 6e4 to 1.2e6 N m s/rad, c_sy from 1e4 to "
               "1.6e5 N s/m (c_sy_end in its baseline ratio, 1/2). Ride: worst car, "
               "Wd-weighted lateral floor acceleration, H2 norm (all frequencies), 300 km/h, "
               "ERRI low alignment; cross-level left at rest (ERRI gives no coherence between "
               "cross-level and alignment; the dampers act on the alignment path first). "
               f"Nominal: {nom['critical_kmh']:.1f} km/h, {nom['rms']:.4f} m/s². Points "
               "unstable at 300 km/h have no ride value.</p>")
        return (txt + r.save(cp.figure, "beyond-pareto", "Critical speed against lateral ride; "
                             "stars: the non-dominated set.")
                + r.table(["c_jt (N m s/rad)", "c_sy (N s/m)", "critical speed (km/h)",
                           "worst-car Wd RMS (m/s²)"], rows)
                + r.csv("beyond-pareto", ["c_yaw", "c_sy", "critical_kmh", "rms", "pareto"],
                        [(p["c_yaw"], p["c_sy"], p["critical_kmh"],
                          None if not np.isfinite(p["rms"]) else p["rms"],
                          int((i, j) in tr.pareto))
                         for (i, j), p in zip([(i, j) for i in range(tr.c_yaw.size)
                                               for j in range(tr.c_sy.size)],
                                              tr.points("all"), strict=True)]))

    r.add(SECTION, "beyond-pareto", "Yaw-damper trade-off: critical speed against lateral "
          "ride (Pareto front)", pareto)

    def controllers():
        from ..design import compare_yaw_controllers
        from ..models.lateral import lateral_model

        cmp = compare_yaw_controllers(lateral_model(r.consist(n)), V, vmin_kmh=r.vmin,
                                      vmax_kmh=r.vmax, step_kmh=20.0 if r.quick else 10.0)
        h2 = cmp.h2
        r.set_head("beyond_h2_rms", h2.max_rms)
        r.set_head("beyond_h2_critical_kmh", h2.critical_kmh)
        cp = cmp.plot()
        rows = [(html.escape(x.label), fmt_value(x.critical_kmh, ".1f"),
                 fmt_value(x.max_rms, ".4f"), fmt_value(x.mean_rms, ".4f"),
                 fmt_value(x.torque_rms, ".0f")) for x in cmp.rows]
        txt = ("<p>Yaw actuators (one per truck, in parallel with the yaw dampers). LQR: "
               "full-state feedback, default weights (1 mm / 1 mrad, 100 N m), designed at "
               "300 km/h. H2: <code>control.h2syn</code> with track alignment (through its "
               "shaping filter) and sensor noise in "
               f"({h2.noise[0]:g} rad/s, {h2.noise[1]:g} m/s²), truck yaw rates and car-body "
               f"lateral accelerations measured, Wd floor accelerations plus rho = {h2.rho:g} "
               f"(m/s² per N m) times the torques minimised; {h2.controller.nstates}-state "
               "controller designed at 300 km/h. Critical speeds with the fixed controllers "
               "(the H2 loop: spectral-abscissa scan with root bracketing, "
               "<code>critical_speed(method='scan')</code>); ride at 300 km/h, track "
               "only (no sensor noise).</p>")
        return (txt + r.save(cp.figure, "beyond-yaw-control", "Passive, LQR and H2 on both "
                             "criteria.")
                + r.table(["design", "critical speed (km/h)", "worst-car RMS (m/s²)",
                           "mean RMS (m/s²)", "torque RMS (N m)"], rows)
                + r.csv("beyond-yaw-control", ["design", "critical_kmh", "max_rms", "mean_rms",
                                               "torque_rms"],
                        [(x.label, x.critical_kmh, x.max_rms, x.mean_rms, x.torque_rms)
                         for x in cmp.rows]))

    r.add(SECTION, "beyond-yaw-control", "Yaw actuators: passive, LQR and H2 on both criteria",
          controllers)


def add_arrangement_items(r) -> None:
    """Add the arrangement items: every arrangement with every coupler model, and the
    critical speed of the power-car consist over the coupler's lateral stiffness.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method.
    """
    n = 4 if r.quick else max(r.n, 4)
    names = ("baseline", "pinned") if r.quick else ("baseline", "free", "pinned", "buffered")
    tgv = ["conventional", n - 2, "conventional"]
    r.head("beyond_arrangement_lowest_kmh", f"Lowest critical speed of the arrangement study "
           f"({n} bodies)", "km/h", None)
    r.head("beyond_coupler_worst_kmh", f"Lowest critical speed on the grid of coupler lateral "
           f"stiffnesses (C+{n - 2}+C)", "km/h", None)

    def arrangements():
        from ..plotting.studies import arrangement_plot
        from ..studies.arrangement import arrangement_study, coupler_models, standard_arrangements

        models = coupler_models()
        tab = arrangement_study(standard_arrangements(n), names, params=r.params,
                                vmin_kmh=r.vmin, vmax_kmh=r.vmax, n_jobs=r.n_jobs)
        r.results["beyond-arrangement"] = tab
        v = tab["critical_speed_kmh"]
        if np.any(np.isfinite(v)):
            r.set_head("beyond_arrangement_lowest_kmh", float(np.nanmin(v)))
        ref = v[0] if np.isfinite(v[0]) else None
        cp = arrangement_plot(tab, reference=ref)
        cpl = r.params.section("coupler")
        model_rows = [(html.escape(m.name),
                       fmt_value(m.values.get("k_y", cpl["k_y"]), ".3g"),
                       fmt_value(m.values.get("k_yaw", cpl["k_yaw"]), ".3g"),
                       html.escape(m.description), html.escape(m.source))
                      for m in models.values() if m.name in names]
        rows = [(html.escape(rec["arrangement"]), html.escape(rec["coupler"]),
                 fmt_value(rec["critical_speed_kmh"], ".1f") if rec["outcome"] == "critical"
                 else html.escape(rec["outcome"].replace("_", " ")),
                 fmt_value(rec["frequency_hz"], ".3f"),
                 f"{html.escape(rec['largest_element'] or '–')} "
                 f"({html.escape(describe_element(rec['largest_element']))})",
                 html.escape(rec["critical_location"] or "–"),
                 fmt_value(rec["critical_block_share"], ".2f"))
                for rec in tab.records()]
        txt = (f"<p>The report's closing question: how the arrangement of conventional and "
               f"articulated vehicles changes stability, and how their coupling is to be "
               f"modelled. Each arrangement is {n} car bodies or fewer, front to rear "
               f"(<code>C</code>: a conventional vehicle, the <code>[conventional]</code> "
               f"power car, 68 t on two trucks of its own; a number: an articulated set with "
               f"Model II ends); <code>{n}</code> is the pure articulated set (dashed line). "
               f"Every arrangement with couplers is run with every coupler model below; the "
               f"coupler element is a lateral spring between the coupler faces and a yaw "
               f"spring between the bodies (<code>articss/data/couplers.toml</code>, "
               f"docs/arrangement.md). Location: the block holding the critical mode's "
               f"largest element and, for an articulated set, its front third, interior or "
               f"rear third; share: the fraction of the mode's squared lateral amplitude in "
               f"that block.</p>"
               + r.table(["coupler model", "k_y (N/m)", "k_yaw (N m/rad)", "what it models",
                          "source"], model_rows))
        return (txt + r.save(cp.figure, "beyond-arrangement", "Critical speed per "
                             "arrangement: marker = coupler model, colour = where the "
                             "critical mode's largest element lies.")
                + r.table(["arrangement", "coupler", "critical speed (km/h)",
                           "frequency (Hz)", "largest element", "location",
                           "share in block"], rows)
                + r.csv_text("beyond-arrangement", tab.to_csv()))

    r.add(CURVING_SECTION, "beyond-arrangement", "Arrangement of conventional and articulated "
          "vehicles, and the coupler model", arrangements)

    def coupler_sweep():
        from ..plotting.studies import coupler_sweep_plot
        from ..studies.arrangement import coupler_models
        from ..studies.sweeps import sweep

        vals = ([0.0, 1e4, 1e5, 5e5, 1e6, 1e7] if r.quick
                else [0.0] + [float(x) for x in np.geomspace(1e4, 1e8, 17)])
        tab = sweep("coupler.k_y", vals, params=r.params, blocks=tgv, vmin_kmh=r.vmin,
                    vmax_kmh=r.vmax, n_jobs=r.n_jobs)
        v = tab["critical_speed_kmh"]
        if np.any(np.isfinite(v)):
            r.set_head("beyond_coupler_worst_kmh", float(np.nanmin(v)))
        models = coupler_models()
        base_ky = r.params.section("coupler")["k_y"]
        marks = {"baseline": base_ky, "pinned": models["pinned"].values["k_y"]}
        cp = coupler_sweep_plot(tab, marks=marks,
                                title=f"C+{n - 2}+C, coupler yaw stiffness "
                                f"{r.params.section('coupler')['k_yaw']:g} N m/rad")
        rows = [(fmt_value(rec["value"], ".3g"), fmt_value(rec["critical_speed_kmh"], ".1f"),
                 fmt_value(rec["frequency_hz"], ".3f"),
                 html.escape(rec["largest_element"] or "–")) for rec in tab.records()]
        x = tab["coupler.k_y"]
        k = int(np.nanargmin(v)) if np.any(np.isfinite(v)) else None
        worst = ("" if k is None else f" The lowest, {v[k]:.1f} km/h, is at k_y = "
                 f"{x[k]:.3g} N/m, its largest element "
                 f"{html.escape(describe_element(tab['largest_element'][k]))}.")
        ends = (f"{fmt_value(v[0], '.1f')} km/h for a free drawbar (k_y = {x[0]:g}) and "
                f"{fmt_value(v[-1], '.1f')} km/h at {x[-1]:.3g} N/m (near the rigid pin)")
        txt = (f"<p>The coupling model decides the answer: the power-car consist "
               f"<code>C+{n - 2}+C</code> over the coupler's lateral stiffness k_y (both "
               f"couplers; yaw stiffness and damping as the parameter set): {ends}.{worst} "
               f"A compliant centring spring between the two limits couples the power car's "
               f"lateral motion to the articulated set's end truck (docs/arrangement.md).</p>")
        return (txt + r.save(cp.figure, "beyond-coupler-sweep", "Critical speed against the "
                             "coupler lateral stiffness; dashed: the baseline and pinned "
                             "coupler models; dotted: k_y = 0 (free drawbar).")
                + r.table(["k_y (N/m)", "critical speed (km/h)", "frequency (Hz)",
                           "largest element"], rows)
                + r.csv_text("beyond-coupler-sweep", tab.to_csv()))

    r.add(CURVING_SECTION, "beyond-coupler-sweep", "Coupler lateral stiffness: critical speed "
          "of the power-car consist", coupler_sweep)


#: The subsections of the curving and arrangement section, in page order: functions of the
#: run (``fn(r)``) adding their items to :data:`CURVING_SECTION`.
CURVING_ARRANGEMENT_PARTS = (add_curving_items, add_arrangement_items)


def add_curving_arrangement_items(r) -> None:
    """Add the items of "Beyond the report: curving and arrangement" to a run.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; each function of :data:`CURVING_ARRANGEMENT_PARTS` adds its items.
    """
    for part in CURVING_ARRANGEMENT_PARTS:
        part(r)
