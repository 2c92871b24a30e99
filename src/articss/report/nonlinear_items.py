"""Report item of issue 24, item 6: the linear designs on the nonlinear plant.

The section "Beyond the report: linear designs on the nonlinear plant"
(:data:`NONLINEAR_SECTION`) holds one item: the passive consist, the passive optimum of the
yaw damping and the LQR and H2 yaw controllers of :mod:`articss.design`, closed around the
nonlinear one-car consist on S1002/60E1 at 1:40 with the actuator torque saturated
(:func:`articss.design.nonlinear_designs`): linear against nonlinear critical speeds and ride.
One car whatever the report's consist: the H2 loop runs through ``control.input_output_response``
(a 4 s ride of one car: about 17 s of CPU). Quick mode: the passive consist and the LQR on a
2 s ride, no ramp-downs and no H2 (said on the page).
"""

from __future__ import annotations

import html

from .page import fmt_value

__all__ = ["add_nonlinear_items", "NONLINEAR_SECTION", "NONLINEAR_PAIR"]

#: Section of the item; its title is in :func:`articss.report.page.render_page`.
NONLINEAR_SECTION = "nonlinear"
#: The wheel-rail pair of the nonlinear plant.
NONLINEAR_PAIR = "S1002/60E1/40"


def add_nonlinear_items(r) -> None:
    """Add the linear-designs-on-the-nonlinear-plant item to a run.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; the item is added with its ``add`` method.
    """
    r.head("nonlinear_lqr_critical_kmh", "Nonlinear critical speed (ramp-down) of the LQR "
           "yaw control on S1002/60E1 1:40, 1 car, torque saturated", "km/h", None)

    def designs():
        from ..design.nonlinear_plant import nonlinear_designs

        if r.quick:
            res = nonlinear_designs(designs=("passive", "LQR"), ramps=False, ride_duration=2.0,
                                    contact=NONLINEAR_PAIR)
        else:
            res = nonlinear_designs(contact=NONLINEAR_PAIR)
        r.results["nonlinear-designs"] = res
        try:
            r.set_head("nonlinear_lqr_critical_kmh", res.row("LQR").nonlinear_critical_kmh)
        except KeyError:
            pass
        rows = [(html.escape(x.label), fmt_value(x.linear_critical_kmh, ".1f"),
                 fmt_value(x.nonlinear_critical_kmh, ".1f"), html.escape(x.ramp_message),
                 fmt_value(x.ride_linear_rms, ".4f"), fmt_value(x.ride_nonlinear_rms, ".4f"),
                 html.escape(x.ride_status), fmt_value(x.peak_torque, ".0f"),
                 "yes" if x.saturated else "no", html.escape(x.path)) for x in res.rows]
        quick = (" <strong>Quick mode: the passive consist and the LQR only, a 2 s ride, no "
                 "ramp-downs (the nonlinear critical speeds are not computed) and no H2 "
                 "(its loop runs through python-control).</strong>" if r.quick else "")
        ramp = ("" if res.ramp is None else
                f" Nonlinear critical speed: ramp-down from {3.6 * res.ramp.v_start:.0f} to "
                f"{3.6 * res.ramp.v_end:.0f} km/h at {res.ramp.decel:g} m/s² after "
                f"{res.ramp.hold_s:g} s, the leading wheelset started 5 mm off centre; "
                "'not found' rows say why.")
        txt = (f"<p>The linear designs of the design package (constant conicity, LQR and H2 "
               f"designed at {3.6 * res.design_speed:.0f} km/h, the passive optimum "
               f"c_jtm = c_jtf = c_yaw_end = {res.optimum_damping:.3g} N m s/rad) closed "
               f"around the nonlinear consist ({html.escape(res.consist)}) on "
               f"{NONLINEAR_PAIR}, {html.escape(res.creep_law)} creep, with the torque "
               f"saturated at {res.u_max:g} N m. Linear critical speed: the design's own "
               f"closed-loop linear model.{ramp} Ride: worst-car RMS of the floor lateral "
               f"acceleration (unweighted) at {3.6 * res.ride_speed:.0f} km/h on "
               f"{html.escape(res.track)} alignment (seed {res.seed}, {res.ride_duration:g} "
               f"s, the first second left out), linear = the table plant's linearisation "
               f"with the unsaturated controller on the same track.{quick}</p>"
               + "".join(f"<p class='note'>{html.escape(n)}</p>" for n in res.notes[-3:]))
        cp = res.plot()
        return (txt + r.save(cp.figure, "nonlinear-designs", "Critical speeds and ride of the "
                             "linear designs, linear beside nonlinear.")
                + r.table(["design", "linear critical (km/h)", "nonlinear critical (km/h)",
                           "ramp-down", "ride linear (m/s²)", "ride nonlinear (m/s²)",
                           "ride run", "peak torque (N m)", "saturated", "loop"], rows)
                + r.csv("nonlinear-designs", ["design", "linear_critical_kmh",
                                              "nonlinear_critical_kmh", "ramp_message",
                                              "ride_linear_rms", "ride_nonlinear_rms",
                                              "ride_status", "peak_torque_nm", "saturated"],
                        [(x.label, x.linear_critical_kmh, x.nonlinear_critical_kmh,
                          x.ramp_message.replace(",", ";"), x.ride_linear_rms,
                          x.ride_nonlinear_rms,
                          x.ride_status, x.peak_torque, x.saturated) for x in res.rows]))

    r.add(NONLINEAR_SECTION, "nonlinear-designs", "Linear designs on the nonlinear plant: "
          "critical speeds and ride", designs)
