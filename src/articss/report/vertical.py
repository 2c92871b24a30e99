"""Chapter 3 of the report (vertical response, §3.3), as report items.

Table 3-3 and mode shapes (Figures 3-3..3-5), transfer functions (3-6..3-13), Table 3-4,
track PSD (3-14), acceleration PSDs (3-15..3-18), RMS along the consist (3-19..3-21),
one-third-octave RMS against the ISO reduced-comfort boundary (3-22..3-25) and the
response to the three discrete irregularities of §3.2.4.
"""

from __future__ import annotations

import html

import numpy as np

from ..calibration.report_values import REPORT_VALUES, G
from .page import badge, fmt_value

__all__ = ["add_vertical_items"]

# Discrete irregularities of §3.2.4 (eq. 3-25..3-27). The report gives no amplitudes or
# lengths; these are typical values [assumed]: a dipped rail joint on 39 ft (11.9 m) rails, a
# 20 m weak-subgrade dip, a 10 m grade-crossing ramp.
_DISCRETE = (("rectified-sine", 0.010, 11.9, "rail joint (eq. 3-25)"),
             ("cosine-bump", 0.020, 20.0, "weak subgrade (eq. 3-26)"),
             ("sine-section", 0.010, 10.0, "grade crossing (eq. 3-27)"))



def add_vertical_items(r) -> None:  # noqa: C901
    """Add the vertical items (report chapter 3, §3.3) to a run, in page order.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run; items are added with its ``add`` method.
    """
    from ..checks import KMH

    p = r.params
    V = 300.0 * KMH
    cars, joints = r.picks()
    nf = 700 if r.quick else 2500
    f = np.linspace(0.05, 25.0, nf)
    vm_ref = REPORT_VALUES["vertical_modes"]
    r.head("vertical_body_modes", "Lightly damped car-body modes (vertical)", "", 12, "d")
    r.head("vertical_f_min_hz", "Lowest car-body mode frequency", "Hz", vm_ref["f_min_hz"],
           ".3f")
    r.head("vertical_f_max_hz", "Highest car-body mode frequency", "Hz", vm_ref["f_max_hz"],
           ".3f")
    r.head("vertical_zeta_min", "Smallest car-body mode damping ratio", "",
           vm_ref["zeta_min"], ".3f")

    def model():
        from ..models.vertical import vertical_model
        from ..stability.modal import modes

        vm = vertical_model(r.consist())
        mt = modes(vm)
        r.results["vertical"] = (vm, mt)
        body = mt.body_modes()
        ref = REPORT_VALUES["table_3_3"]
        r.set_head("vertical_body_modes", len(body))
        if body:
            r.set_head("vertical_f_min_hz", min(m.frequency_hz for m in body))
            r.set_head("vertical_f_max_hz", max(m.frequency_hz for m in body))
            r.set_head("vertical_zeta_min", min(m.damping_ratio for m in body))
        arts = sorted(body, key=lambda m: m.frequency_hz)
        rows = []
        for k in range(max(len(arts), len(ref))):
            a = arts[k] if k < len(arts) else None
            b = ref[k] if k < len(ref) else None
            rows.append((str(k + 1),
                         fmt_value(a.frequency_hz if a else None, ".3f"),
                         fmt_value(a.damping_ratio if a else None, ".4f"),
                         html.escape(a.largest) if a else "–",
                         fmt_value(b[0] if b else None, ".3f"),
                         fmt_value(b[1] if b else None, ".4f"),
                         html.escape(b[2]) if b else "–",
                         badge(a.frequency_hz if a and b else None, b[0] if b else None)))
        txt = (f"<p>{html.escape(r.consist().describe())}: {vm.n_dof} DOF, {len(mt)} modes "
               f"(oscillatory), {len(body)} car-body modes (largest element a joint). Both "
               "columns sorted by frequency; rows pair by rank, not by shape.</p>")
        return (txt + r.table(["#", "f articss (Hz)", "ζ articss", "largest articss",
                               "f report (Hz)", "ζ report", "largest report", "f diff"], rows)
                + r.csv("table-3-3", ["frequency_hz", "damping_ratio", "largest"],
                        [(m.frequency_hz, m.damping_ratio, m.largest) for m in mt.modes]))

    r.add("vertical", "table-3-3", "Table 3-3: lightly damped vertical modes", model)

    def mode_shapes(fid, targets, fig_no):
        def fn():
            from ..plotting.stability import vertical_mode_plot

            vm, mt = r.need("vertical")
            body = mt.body_modes() or mt.modes
            rows, chosen, titles = [], [], []
            # Each report mode gets its own articss mode: the nearest one not already shown
            # (in this figure or an earlier one), so that no mode is drawn twice.
            shown = r.results.setdefault("vertical-modes-shown", set())
            for ft in targets:
                free = [mm for mm in body if id(mm) not in shown] or body
                m = min(free, key=lambda mm: abs(mm.frequency_hz - ft))
                shown.add(id(m))
                chosen.append(m)
                titles.append(f"report {ft} Hz; articss {m.frequency_hz:.3f} Hz, "
                              f"ζ = {m.damping_ratio:.3f} (largest {m.largest})")
                rows.append((f"{ft}", fmt_value(m.frequency_hz, ".3f"),
                             fmt_value(m.damping_ratio, ".3f"), html.escape(m.largest),
                             badge(m.frequency_hz, ft)))
            fig = vertical_mode_plot(vm, chosen, title=titles).figure
            what = " and ".join(f"{ft} Hz" for ft in targets)
            shapes = "shapes" if len(targets) > 1 else "shape"
            return (r.save(fig, fid, f"Figure {fig_no}. Vertical car-body mode {shapes} of the "
                           f"articss modes nearest the report's {what} (each articss mode "
                           "shown once across Figures 3-3 to 3-5): car bodies (lines, bounce "
                           "at the joints from cg bounce and pitch), joints (circles), trucks "
                           "(squares); real part of the mode normalised to its largest "
                           "element.")
                    + r.table(["report mode (Hz)", "articss mode (Hz)", "ζ articss",
                               "largest element", "diff"], rows))
        return fn

    r.add("vertical", "fig-3-3", "Figure 3-3: mode shapes near 1.91 and 2.0 Hz",
          mode_shapes("fig-3-3", (1.91, 2.0), "3-3"))
    r.add("vertical", "fig-3-4", "Figure 3-4: mode shapes near 1.635 and 1.72 Hz",
          mode_shapes("fig-3-4", (1.635, 1.72), "3-4"))
    r.add("vertical", "fig-3-5", "Figure 3-5: mode shape near 1.192 Hz",
          mode_shapes("fig-3-5", (1.192,), "3-5"))

    def tf_item(fid, outputs, title, speeds=(300.0,), ylabel="|H|"):
        def fn():
            from ..plotting.ride import transfer_function_plot

            vm, _ = r.need("vertical")
            cols, header, frds, labels = [f], ["frequency_hz"], [], []
            for sp in speeds:
                frd = vm.frequency_response(sp * KMH, frequencies_hz=f, outputs=list(outputs))
                frds.append(frd)
                for i, name in enumerate(outputs):
                    # Legend: the output names as requested (the FRD's signal names replace
                    # '.' by '_'), and the speed when there are several.
                    labels.append(name if len(speeds) == 1 else f"{name}, {sp:.0f} km/h")
                    cols.append(np.abs(frd.frdata[i, 0]))
                    header.append(f"{name}@{sp:.0f}kmh")
            fig = transfer_function_plot(frds, labels=labels, ylabel=ylabel, title=title).figure
            return (r.save(fig, fid, title + ". Input: track elevation at the leading "
                           "wheelset, exact wheelset delays.")
                    + r.csv(fid, header, np.column_stack(cols).tolist()))
        return fn

    cz = [f"car{c}.z" for c in cars]
    cp = [f"car{c}.pitch" for c in cars]
    jz = [f"joint{j}.z" for j in joints]
    last = f"joint{r.n + 1}.z"
    tfs = [
        ("fig-3-6", cz, "Figure 3-6: car body bounce transfer functions (300 km/h)", (300.0,),
         "|z/z_track| (m/m)"),
        ("fig-3-7", cp, "Figure 3-7: car body pitch transfer functions (300 km/h)", (300.0,),
         "|pitch/z_track| (rad/m)"),
        ("fig-3-8", jz, "Figure 3-8: joint transfer functions (300 km/h)", (300.0,),
         "|z/z_track| (m/m)"),
        ("fig-3-9", [last], f"Figure 3-9: {last} at 280, 300, 320 km/h",
         (280.0, 300.0, 320.0), "|z/z_track| (m/m)"),
        ("fig-3-10", [f"car{r.n}.pitch", last], f"Figure 3-10: car {r.n} pitch and {last} "
         "(300 km/h)", (300.0,), "|H| (rad/m, m/m)"),
        ("fig-3-11", [c + "_acc" for c in cz], "Figure 3-11: bounce acceleration transfer "
         "functions (300 km/h)", (300.0,), "|a/z_track| ((m/s²)/m)"),
        ("fig-3-12", [c + "_acc" for c in cp], "Figure 3-12: pitch acceleration transfer "
         "functions (300 km/h)", (300.0,), "|α/z_track| ((rad/s²)/m)"),
        ("fig-3-13", [j + "_acc" for j in jz], "Figure 3-13: joint acceleration transfer "
         "functions (300 km/h)", (300.0,), "|a/z_track| ((m/s²)/m)"),
    ]
    for fid, outs, title, speeds, ylabel in tfs:
        r.add("vertical", fid, title, tf_item(fid, outs, title, speeds, ylabel))

    r.head("dropout_car1_hz", "First truck-spacing dropout, car 1 bounce (Table 3-4)", "Hz",
           2.13, ".2f")

    def table_3_4():
        from ..ride.dropouts import dropout_frequencies

        consist = r.consist()
        d = dropout_frequencies(consist, V)
        # The report evidently used V = 83.3 m/s and rounded V/(2L) to 0.01 Hz.
        d_rep = dropout_frequencies(consist, 83.3, decimals=2)
        r.set_head("dropout_car1_hz", d[1]["bounce_hz"][1] if len(d[1]["bounce_hz"]) > 1
                   else None)
        ref = REPORT_VALUES["table_3_4"]
        rows, csvrows = [], []
        for c in cars:
            refkey = "car 6" if c not in (1, r.n) else "cars 1, 10"
            for kind in ("bounce_hz", "pitch_hz"):
                a = d[c][kind]
                b = d_rep[c][kind]
                rr = ref[refkey][kind]
                rows.append((f"car {c}", kind[:-3], ", ".join(f"{x:.3f}" for x in a),
                             ", ".join(f"{x:.2f}" for x in b),
                             ", ".join(f"{x:.2f}" for x in rr) + f" ({refkey})",
                             "exact" if np.allclose(b[:len(rr)], rr, atol=0.006) and
                             len(b) >= len(rr) else "differs"))
                csvrows += [(c, kind[:-3], x) for x in a]
        return (r.table(["car", "kind", "articss, V = 300 km/h (Hz)",
                         "articss with the report's rounding", "report", "match"], rows)
                + r.csv("table-3-4", ["car", "kind", "frequency_hz"], csvrows))

    r.add("vertical", "table-3-4", "Table 3-4: dropout frequencies (eq. 3-28, 3-29)", table_3_4)

    def track_psd():
        from ..plotting.ride import track_psd_plot
        from ..ride.track import track_spectrum

        sp = track_spectrum("seed6")
        ff = np.geomspace(0.05, 50.0, 400)
        s = sp.temporal_hz(ff, V)
        fig = track_psd_plot(sp, V, ff, title="Figure 3-14: class 6 vertical profile PSD at "
                             "300 km/h").figure
        return (r.save(fig, "fig-3-14", "Figure 3-14. Eq. 3-23, Table 3-1 class 6 with A_y "
                       "corrected to 1.5e-6 (docs/track-and-ride.md: the printed 1.5e-5 "
                       "exceeds class 5).")
                + r.csv("fig-3-14", ["frequency_hz", "psd_m2_per_hz"],
                        list(zip(ff, s, strict=True))))

    r.add("vertical", "fig-3-14", "Figure 3-14: track PSD, class 6, 300 km/h", track_psd)

    def psd_item(fid, outputs, title, speeds=(300.0,)):
        def fn():
            from ..plotting.ride import response_psd_plot
            from ..ride.response import response_psd
            from ..ride.track import track_spectrum

            vm, _ = r.need("vertical")
            sp = track_spectrum("seed6")
            cols, header, results, labels = [f], ["frequency_hz"], [], []
            for s_kmh in speeds:
                res = response_psd(vm, s_kmh * KMH, sp, f, list(outputs))
                results.append(res)
                for i, name in enumerate(outputs):
                    scale = 1.0 if ".pitch" in name else G ** 2  # g²/Hz but (rad/s²)²/Hz
                    labels.append(name if len(speeds) == 1 else f"{name}, {s_kmh:.0f} km/h")
                    cols.append(res.psd[i] / scale)
                    header.append(f"{name}@{s_kmh:.0f}kmh")
            fig = response_psd_plot(results, labels=labels, g=G, title=title).figure
            return (r.save(fig, fid, title + ": power spectral density of the responses named "
                           "in the legend, class 6 track (Table 3-1), exact wheelset delays; "
                           "pitch in (rad/s²)²/Hz, accelerations in g²/Hz.")
                    + r.csv(fid, header, np.column_stack(cols).tolist()))
        return fn

    r.add("vertical", "fig-3-15", "Figure 3-15: bounce acceleration PSDs",
          psd_item("fig-3-15", [c + "_acc" for c in cz], "Figure 3-15: bounce acceleration "
                   "PSDs (300 km/h)"))
    r.add("vertical", "fig-3-16", "Figure 3-16: pitch acceleration PSDs",
          psd_item("fig-3-16", [c + "_acc" for c in cp], "Figure 3-16: pitch acceleration "
                   "PSDs (300 km/h)"))
    r.add("vertical", "fig-3-17", f"Figure 3-17: car {r.n} bounce acceleration PSD vs speed",
          psd_item("fig-3-17", [f"car{r.n}.z_acc"], f"Figure 3-17: car {r.n} bounce "
                   "acceleration PSD at 280, 300, 320 km/h", (280.0, 300.0, 320.0)))
    r.add("vertical", "fig-3-18", "Figure 3-18: joint acceleration PSDs",
          psd_item("fig-3-18", [j + "_acc" for j in jz], "Figure 3-18: joint acceleration "
                   "PSDs (300 km/h)"))

    r.head("rms_car_last_bounce_g", f"RMS bounce acceleration car {r.n}, 300 km/h, 0-50 Hz",
           "g", None, ".4f")
    r.head("rms_car1_bounce_g", "RMS bounce acceleration car 1, 300 km/h, 0-50 Hz", "g", None,
           ".4f")

    def rms_item():
        from ..plotting.ride import consist_rms_plot
        from ..ride.response import consist_rms
        from ..ride.track import track_spectrum

        vm, _ = r.need("vertical")
        sp = track_spectrum("seed6")
        speeds = (280.0, 300.0, 320.0) if r.quick else (250.0, 280.0, 300.0, 320.0)
        npts = 2001 if r.quick else 5001
        res = {s: consist_rms(vm, s * KMH, sp, n_points=npts) for s in speeds}
        r.results["rms"] = res
        names = [("bounce", "fig-3-19", "RMS bounce acceleration (g)", G),
                 ("pitch", "fig-3-20", "RMS pitch acceleration (rad/s²)", 1.0),
                 ("joint", "fig-3-21", "RMS joint acceleration (g)", G)]
        body = ""
        for kind, fid, ylabel, scale in names:
            rows = [[s] + [x / scale for x in res[s][kind].values()] for s in speeds]
            labels = list(res[speeds[0]][kind])
            fig = consist_rms_plot({s: res[s] for s in speeds}, kind, g=G,
                                   title=f"Figure {fid[4:]}: {ylabel.split(' (')[0]} along "
                                   "the consist, 0-50 Hz, class 6").figure
            body += r.save(fig, fid, f"Figure {fid[4:]}. Report: RMS increases with speed and "
                           "towards the end of the consist; the end is largest.")
            body += r.csv(fid, ["speed_kmh"] + labels, rows)
        b = res[300.0]["bounce"]
        first, lastc = b[f"car{cars[0]}"] / G, b[f"car{r.n}"] / G
        r.set_head("rms_car1_bounce_g", first)
        r.set_head("rms_car_last_bounce_g", lastc)
        rows = [("rear car vs front car (300 km/h)", f"{lastc:.4f} g vs {first:.4f} g",
                 "rear larger", "agrees" if lastc > first else "differs"),
                ("car RMS at 320 vs 280 km/h", f"{res[320.0]['bounce'][f'car{r.n}'] / G:.4f} vs "
                 f"{res[280.0]['bounce'][f'car{r.n}'] / G:.4f} g", "increases with speed",
                 "agrees" if res[320.0]['bounce'][f'car{r.n}'] > res[280.0]['bounce'][
                     f'car{r.n}'] else "differs")]
        return body + r.table(["check", "articss", "report", ""], rows)

    r.add("vertical", "fig-3-19", "Figures 3-19..3-21: RMS accelerations along the consist",
          rms_item)

    def third_octave(fid, car, reduced):
        def fn():
            from ..models.vertical import vertical_model
            from ..plotting.ride import third_octave_plot
            from ..ride.response import third_octave_response
            from ..ride.track import track_spectrum
            from ..ride.weighting import iso2631_reduced_comfort

            if reduced:
                pr = p.replace(k_sz=p.k_sz / 10.0, c_sz=p.c_sz / 10.0)
                vm = vertical_model(r.consist(params=pr))
            else:
                vm, _ = r.need("vertical")
            c = vm.consist.car(car)
            outs = [f"car{car}.z_acc", f"joint{c.front_joint}.z_acc",
                    f"joint{c.rear_joint}.z_acc"]
            res = third_octave_response(vm, V, track_spectrum("seed6"), outs,
                                        n_points=4001 if r.quick else 10001)
            fc = res.bands.nominal
            iso = iso2631_reduced_comfort(fc, "vertical", 1.0, out_of_range="nan")
            what = " (k_sz, c_sz / 10)" if reduced else ""
            fig = third_octave_plot(
                res, [o.replace("_acc", "") for o in outs], boundary=iso,
                boundary_label="ISO 2631 reduced comfort, 1 h", g=G,
                title=f"Figure {fid[4:]}: car {car} one-third-octave RMS, 300 km/h{what}"
            ).figure
            over = [int(np.nansum(res.rms[i] > iso)) for i in range(len(outs))]
            rows = [(o.replace("_acc", ""), str(n)) for o, n in zip(outs, over, strict=True)]
            if not reduced:
                r.results.setdefault("iso_over", {})[car] = dict(zip(outs, over, strict=True))
            txt = ("<p class='statement'>Report: “for the joint locations, the values exceed "
                   "the comfort level limits”" + ("; with reduced secondary stiffness and "
                                                  "damping “the larger response [shifts] to the "
                                                  "higher frequency levels”" if reduced else "")
                   + ".</p>")
            cap = (f"Figure {fid[4:]}. One-third-octave band RMS vertical acceleration (g) of "
                   f"car {car} body cg and its two joints at 300 km/h on class 6 track"
                   + (", secondary vertical stiffness and damping divided by 10" if reduced
                      else "")
                   + ", against the ISO 2631 reduced-comfort boundary for 1 h exposure "
                   "(dashed line).")
            return (r.save(fig, fid, cap) + txt
                    + r.table(["location", "bands above the ISO boundary"], rows)
                    + r.csv(fid, ["centre_hz", "iso_g"] + [o for o in outs],
                            np.column_stack([fc, iso / G] + [res.rms[i] / G for i in
                                                             range(len(outs))]).tolist()))
        return fn

    r.add("vertical", "fig-3-22", "Figure 3-22: car 1 one-third-octave RMS vs ISO",
          third_octave("fig-3-22", 1, False))
    r.add("vertical", "fig-3-23", f"Figure 3-23: car {r.n} one-third-octave RMS vs ISO",
          third_octave("fig-3-23", r.n, False))
    r.add("vertical", "fig-3-24", "Figure 3-24: car 1, secondary vertical reduced tenfold",
          third_octave("fig-3-24", 1, True))
    r.add("vertical", "fig-3-25", f"Figure 3-25: car {r.n}, secondary vertical reduced "
          "tenfold", third_octave("fig-3-25", r.n, True))

    def discrete():
        from ..plotting.ride import discrete_response_plot
        from ..ride.response import discrete_response
        from ..ride.track import DiscreteIrregularity

        vm, _ = r.need("vertical")
        length = float(vm.wheelset_positions[-1])
        dt = 0.004 if r.quick else 0.002
        t = np.arange(0.0, (length + 60.0) / V + 3.0, dt)
        outs = [f"car{c}.z" for c in cars] + [f"joint{r.n + 1}.z"]
        rows, header, cols, responses, titles = [], ["t_s"], [t], [], []
        for kind, h, L, what in _DISCRETE:
            irr = DiscreteIrregularity(kind, h, L, start=5.0)
            tr = discrete_response(vm, V, irr, t, outs)
            responses.append(tr)
            titles.append(f"{kind}, {what}: h = {h * 1e3:.0f} mm, L = {L:g} m, 300 km/h")
            for i, o in enumerate(outs):
                cols.append(tr.y[i])
                header.append(f"{kind}:{o}")
            rows.append((kind, f"{h * 1e3:.0f} mm / {L:g} m",
                         *(f"{np.max(np.abs(tr.y[i])) * 1e3:.2f}" for i in range(len(outs)))))
        fig = discrete_response_plot(responses, titles).figure
        step = max(1, int(round(0.01 / dt)))
        return (r.save(fig, "discrete", "Response to the three discrete irregularities of "
                       "§3.2.4 (amplitudes and lengths assumed; the report gives none and no "
                       "results).")
                + r.table(["irregularity", "h / L"] + [f"peak |{o}| (mm)" for o in outs], rows)
                + r.csv("discrete", header, np.column_stack(cols)[::step].tolist()))

    r.add("vertical", "discrete", "Response to discrete irregularities (eq. 3-25..3-27)",
          discrete)
