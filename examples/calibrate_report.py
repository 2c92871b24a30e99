"""Fit the parameters the report does not document to every number it does report.

Targets (``articss.calibration.report_targets``): Table 2-3 (critical speed, frequency and
critical-mode location at five conicities), the yaw cases of §2.5.2 (k_jt = 0, C_jt = 0, both),
the 1000 kg wheelset of §2.5.3, 5 cars against 10 (§2.5.6) and the vertical car-body modal
range of Table 3-3. Free: the Model II end-truck connection, the end-point mass, c_pz (a damaged
row), i_cy and i_ty, each within the physically plausible range of
``articss.calibration.PLAUSIBLE_RANGES`` (its source is written beside the fitted value).

The fit is a trade-off: the report's high-conicity critical speeds need an end truck that
hunts later, while its frequencies and critical-mode locations pull the other way. The script
traces that trade-off (a Pareto front: the weight of the frequency and location targets against
the speed targets) and ships the point that meets the acceptance of issue 12 (every reported
lateral critical speed within 3 %, the baseline critical frequency within 5 %) with the best
frequencies; when no point meets it, the point whose largest Table 2-3 error is smallest in the
acceptance's units (speeds over 3 %, frequencies over 5 %).

    python examples/calibrate_report.py --out calibration-out    # ~20 min on 2 shared cores
    python examples/calibrate_report.py --out DIR --write-set            # also update the shipped
                                      # src/articss/data/report-calibrated.toml and docs/data
    python examples/calibrate_report.py --quick --out DIR                # CI: seconds
    python examples/calibrate_report.py --out DIR --starts 0 --alphas 0,0.3,1 --jobs 1 \
        --warm docs/data/calibration-report.json --write-set   # refit after a range change

``--warm`` starts each weight's fit from the previous data file's fit at that weight as well
(clipped into today's ranges), so a change of :data:`PLAUSIBLE_RANGES` is refitted from where
the last fit was instead of from scratch; with ``--starts 0`` the base point is the other
start at ``w = 1``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from articss.calibration import Target, calibrate, plausible_free, report_targets  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LATERAL_KEYS = ["c_sy_end", "k_sy_end", "k_yaw_end", "c_yaw_end", "k_sz_end", "c_sz_end",
                "h3_end", "m_j_end"]
VERTICAL_KEYS = ["c_pz", "i_cy", "i_ty"]
#: Weight factors of the frequency and location targets against the speeds (Pareto front).
ALPHAS = (0.0, 0.03, 0.1, 0.3, 1.0)


def reweighted(targets, alpha):
    out = []
    for t in targets:
        # the baseline frequency (lambda = 0.025) is part of the acceptance: always weight 1
        soft = (t.kind == "critical_location"
                or (t.kind == "critical_frequency" and t.overrides.get("conicity") != 0.025))
        w = t.weight * (alpha if soft else 1.0)
        d = t.to_dict()
        d.pop("unit")
        d["weight"] = w
        d["element"] = tuple(d["element"])
        out.append(Target(**d))
    return out


def score(s):
    """Largest Table 2-3 error in units of the acceptance: speeds 3 %, frequencies 5 %."""
    return max(s["max_speed_err_pct"] / 3.0, (s["max_freq_err_pct"] or 0.0) / 5.0)


def summary(res, targets):
    """Largest speed and frequency errors (%), locations matched, per-target rows."""
    rows = res.table()
    sp = [abs(r["fitted_rel"]) * 100 for r in rows if r["kind"] == "critical_speed"]
    fr = [abs(r["fitted_rel"]) * 100 for r in rows if r["kind"] == "critical_frequency"]
    base_f = next((abs(r["fitted_rel"]) * 100 for r in rows
                   if r["kind"] == "critical_frequency" and "0.025" in r["name"]), 0.0)
    loc = [r["fitted"] == 0.0 for r in rows if r["kind"] == "critical_location"]
    return {"max_speed_err_pct": max(sp), "max_freq_err_pct": max(fr) if fr else None,
            "baseline_freq_err_pct": base_f, "locations_matched": int(sum(loc)),
            "acceptance": bool(max(sp) <= 3.0 and base_f <= 5.0)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="two keys, two targets (CI)")
    ap.add_argument("--out", default="calibration-out", help="output directory")
    ap.add_argument("--starts", type=int, default=3, help="Latin-hypercube starts")
    ap.add_argument("--jobs", type=int, default=None, help="parallel workers")
    ap.add_argument("--write-set", action="store_true",
                    help="write src/articss/data/report-calibrated.toml and docs/data/")
    ap.add_argument("--max-nfev", type=int, default=40, help="evaluations per start")
    ap.add_argument("--warm", default=None, metavar="JSON",
                    help="previous calibration-report.json: warm-start each weight from its fit")
    ap.add_argument("--warm-only", action="store_true",
                    help="with --warm: start each weight only from its previous fit (a re-run "
                    "of a converged front, e.g. after a change of the selection rule)")
    ap.add_argument("--alphas", default=None, metavar="W,W,...",
                    help=f"weights of the front (default {','.join(map(str, ALPHAS))}; "
                    "must include 0 and 1)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.time()

    if args.quick:
        targets = [t for t in report_targets(include_vertical=False)
                   if t.kind == "critical_speed" and t.overrides.get("conicity") in (0.025,
                                                                                      0.045)]
        free = plausible_free(["c_sy_end", "k_yaw_end"])
        res = calibrate(targets, free, starts=0, max_nfev=6, n_jobs=1)
        print(res.text())
        res.write(out / "report-calibrated-quick.toml", "quick report targets")
        _figure([(1.0, summary(res, targets))], out / "calibration_pareto.png", None)
        print(f"calibrated {len(free)} keys to {len(targets)} targets in "
              f"{time.time() - t0:.1f} s")
        return 0

    targets = report_targets()
    free = plausible_free(LATERAL_KEYS + VERTICAL_KEYS)
    front, results = [], {}
    alphas = ALPHAS if args.alphas is None else tuple(float(a) for a in args.alphas.split(","))
    if 0.0 not in alphas or 1.0 not in alphas:
        ap.error("--alphas must include 0 and 1 (the two ends of the front)")
    previous = {}
    if args.warm:
        previous = {float(a): f["values"]
                    for a, f in json.loads(Path(args.warm).read_text())["fits"].items()}

    def fit(alpha, starts, warm):
        ts = reweighted(targets, alpha)
        if args.warm_only:
            starts, warm = 0, []
        warm = list(warm or []) + ([previous[alpha]] if alpha in previous else [])
        t1 = time.time()
        res = calibrate(ts, free, starts=starts, start=warm, seed=int(alpha * 100),
                        include_base=starts > 0 or (args.warm is not None and alpha == 1.0
                                                    and not args.warm_only),
                        n_jobs=args.jobs, max_nfev=args.max_nfev)
        s = summary(res, ts)
        s["elapsed_s"] = time.time() - t1
        print(f"alpha = {alpha:g}: {s}", flush=True)
        front.append((alpha, s))
        results[alpha] = res

    # multi-start at the two ends of the front (frequencies and locations weighted as the
    # speeds; speeds only), then warm starts from both ends for the points between
    fit(1.0, args.starts, None)
    fit(0.0, args.starts, [results[1.0].values])
    for alpha in alphas:
        if alpha not in results:
            fit(alpha, 0, [results[0.0].values, results[1.0].values])
    front.sort()
    ok = [(a, s) for a, s in front if s["acceptance"]]
    if ok:
        alpha = min(ok, key=lambda a_s: (a_s[1]["max_freq_err_pct"], -a_s[0]))[0]
    else:
        # nothing meets the acceptance: the point whose largest Table 2-3 error is smallest in
        # the acceptance's own units (speeds 3 %, frequencies 5 %), not the best speeds at any
        # frequency (2026-12-22 refit within the issue-25 ranges: the speed branch's 3.22 %
        # came with frequencies 13.9 % low, the frequency branch's 3.28 % with 2.1 %)
        alpha = min(front, key=lambda a_s: score(a_s[1]))[0]
    chosen = results[alpha]
    # minimax polish of the chosen trade-off, from its least-squares optimum
    ts = reweighted(targets, alpha)
    mm = calibrate(ts, free, method="minimax", starts=0, start=chosen.values,
                   n_jobs=args.jobs, max_nfev=20)
    s_mm = summary(mm, ts)
    print(f"minimax at alpha = {alpha:g}: {s_mm}")
    # the polish is kept only if it meets as many targets: minimax does not see the targets
    # below the largest residual, which it may let drift (2026-12-15 refit: i_cy left its
    # bound and the top of the body-mode range went from -3.8 % to -8.7 %)
    s_ls = summary(chosen, ts)
    if int(mm.met.sum()) >= int(chosen.met.sum()) and (
            (s_mm["acceptance"] and (not s_ls["acceptance"]
                                     or s_mm["max_freq_err_pct"] <= s_ls["max_freq_err_pct"]))
            or (not s_ls["acceptance"] and score(s_mm) < score(s_ls))):
        chosen = mm
    print(chosen.text())
    label = (f"every reported lateral number and the vertical modal range "
             f"(articss.calibration.report_targets, {len(targets)} targets; frequency and "
             f"location weights x{alpha:g}; lateral model gyroscopic='complete', the default; "
             f"examples/calibrate_report.py)")
    chosen.write(out / "report-calibrated.toml", label)
    data = {"front": [{"alpha": a, **s} for a, s in front], "chosen_alpha": alpha,
            "chosen_method": chosen.method, "minimax": s_mm, "minimax_fit": mm.to_dict(),
            "fits": {str(a): r.to_dict() for a, r in results.items()},
            "chosen": chosen.to_dict(), "elapsed_s": time.time() - t0,
            "settings": {"starts": args.starts, "max_nfev": args.max_nfev, "warm": args.warm,
                         "alphas": list(alphas), "jobs": args.jobs}}
    (out / "calibration-report.json").write_text(json.dumps(data, indent=1, default=float))
    _figure(front, out / "calibration_pareto.png", alpha)
    if args.write_set:
        chosen.write(ROOT / "src" / "articss" / "data" / "report-calibrated.toml", label)
        (ROOT / "docs" / "data").mkdir(exist_ok=True)
        (ROOT / "docs" / "data" / "calibration-report.json").write_text(
            json.dumps(data, indent=1, default=float))
        _figure(front, ROOT / "docs" / "img" / "calibration_pareto.png", alpha)
    print(f"calibrated {len(free)} keys to {len(targets)} targets in "
          f"{time.time() - t0:.1f} s")
    return 0


def _figure(front, path, chosen):
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    xs = [s["max_speed_err_pct"] for _, s in front]
    ys = [s["max_freq_err_pct"] or 0.0 for _, s in front]
    ax.plot(xs, ys, "-", color="0.6", zorder=1)
    sc = ax.scatter(xs, ys, c=[s["locations_matched"] for _, s in front], cmap="viridis",
                    vmin=0, vmax=5, s=60, zorder=2)
    for (a, _), x, y in zip(front, xs, ys, strict=True):
        ax.annotate(f"w={a:g}" + (" (shipped)" if a == chosen else ""), (x, y),
                    textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.axvline(3.0, color="C3", lw=0.8, ls="--")
    ax.set_xlabel("largest critical-speed error, 10 reported speeds (%)")
    ax.set_ylabel("largest critical-frequency error, Table 2-3 (%)")
    ax.set_title("Report calibration: speed vs frequency vs mode location")
    fig.colorbar(sc, ax=ax, label="critical-mode locations matched (of 5)")
    ax.grid(True, alpha=0.3)
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
