"""Steady curving on real wheels and rails (issue 23): one curve and a sweep of 50 radii.

1. One curve, 10 cars, S1002/60E1 at 1:40 (goal < 1 s): ``curve_contact`` end to end (model,
   contact table and setup, solve) and the solve alone on a prepared setup, at R = 4000 m,
   0 mm and R = 600 m, 100 mm cant deficiency. Baseline: the same Newton and continuation
   with a dense finite-difference Jacobian (one perturbation per coordinate, ``n + 1``
   states in one vectorised call of the wheelsets' forces, instead of the sparse one from
   four stacked states). Agreement: the two equilibria, the two Jacobians at the answer
   (the dense one has no sparsity assumed: it checks that the sparse pattern misses
   nothing), the flags. The linear curving's time (issue 15) is printed beside for scale.
2. A sweep of 50 radii, 150-10000 m at 0 mm (goal < 10 s): ``curving_sweep(contact=...)``
   (each curve from its neighbour), with and without the radius of first flange contact.
   Baseline: 50 independent ``curve_contact`` calls on the same setup, each from the linear
   curving. Agreement: every radius's equilibrium and flange flags, and every wheelset's
   offset to 1e-7 m, except where both answers are equilibria of that curve (residual below
   1e-7 of the smallest axle load, Newton's own test): S1002/60E1 has more than one steady
   state where a wheelset sits near the table's contact jump at +-0.225 mm, and the path
   chooses; such radii are counted and printed, with their largest difference.

``--quick``: 3 cars, the two curves and an 8-radius sweep; agreement only (exit 1 when it
fails).

    python benchmarks/bench_curving_contact.py [--quick]
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

import articss
from articss.curving import curve_contact
from articss.curving.contact import _H, ContactSetup, contact_setup
from articss.curving.steady import curve, curving_basis
from articss.curving.studies import curving_sweep
from articss.models.lateral import lateral_model

try:
    from _common import machine, parser, report, timed
except ImportError:  # pragma: no cover - run from elsewhere
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from _common import machine, parser, report, timed

PAIR = "S1002/60E1/40"
CURVES = ((4000.0, 0.0), (600.0, 0.1))
Y_TOL = 1e-7          # m: both solves stop at residuals of 1e-9 of an axle load
JAC_TOL = 1e-4        # of the largest entry: finite differences with h = 1e-7 on both


class DenseJacobianSetup(ContactSetup):
    """The same setup with a dense finite-difference Jacobian (the baseline)."""

    def jacobian(self, q, kappa, speed=None, start=None):
        import scipy.sparse as sp

        q = np.asarray(q, dtype=float)
        n = q.size
        states = q[None, :] + _H * np.vstack([np.zeros(n), np.eye(n)])
        wf = self.wheel_forces(states, kappa, speed)
        g = np.zeros((n + 1, n))
        g[:, self.iy] += wf.lateral_n
        g[:, self.ipsi] += wf.yaw_moment_nm
        g += (self.roll_stiffness * wf.roll_rad) @ self.roll_rows
        d_f = ((g[1:] - g[0]) / _H).T
        return sp.csc_matrix(self.stiffness.toarray() - d_f)


def dense_of(setup: ContactSetup) -> DenseJacobianSetup:
    return DenseJacobianSetup(**{f.name: getattr(setup, f.name)
                                 for f in dataclasses.fields(setup)})


def one_curve(n_cars: int, quick: bool) -> bool:
    consist = articss.articulated(n_cars)
    # the first call of the process also computes the contact table (cached afterwards)
    t_cold, _ = timed(curve_contact, consist, CURVES[0][0], PAIR,
                      cant_deficiency_m=CURVES[0][1])
    if not quick:
        print(f"first call in the process (contact table computed), R = {CURVES[0][0]:.0f} "
              f"m: {t_cold:.3f} s (goal < 1 s: {'met' if t_cold < 1.0 else 'NOT met'})")
    model = lateral_model(consist)
    setup = contact_setup(model, PAIR)
    dense = dense_of(setup)
    basis = curving_basis(model)
    ok = True
    repeat = 1 if quick else 3
    for radius, hd in CURVES:
        t_end, _ = timed(curve_contact, consist, radius, PAIR, cant_deficiency_m=hd,
                         repeat=repeat)
        t_fast, res = timed(curve_contact, None, radius, setup=setup, cant_deficiency_m=hd,
                            repeat=repeat)
        t_base, ref = timed(curve_contact, None, radius, setup=dense, cant_deficiency_m=hd,
                            repeat=repeat)
        t_lin, _ = timed(curve, model, radius, cant_deficiency_m=hd, basis=basis,
                         repeat=repeat)
        both = res.equilibrium and ref.equilibrium
        dq = float(np.max(np.abs(res.q - ref.q))) if both else float("nan")
        flags = both and all(
            (a.flange_contact, a.two_point, a.creep_saturated)
            == (b.flange_contact, b.two_point, b.creep_saturated)
            for a, b in zip(res.wheelsets, ref.wheelsets, strict=True))
        j_s = setup.jacobian(res.q, res.kappa).toarray() if both else None
        j_d = dense.jacobian(res.q, res.kappa).toarray() if both else None
        dj = float(np.max(np.abs(j_s - j_d)) / np.max(np.abs(j_d))) if both else float("nan")
        agree = both and dq < Y_TOL and flags and dj < JAC_TOL
        ok &= agree
        label = (f"{n_cars} cars, R = {radius:.0f} m, {1e3 * hd:.0f} mm: "
                 f"max |y| {1e3 * res.max_y:.3f} mm, Y/Q {res.max_y_over_q:.3f}, "
                 f"{res.iterations} Newton iterations, {res.continuation_steps} continuation "
                 f"steps; dense-Jacobian baseline")
        report(label, None if quick else t_base, None if quick else t_fast,
               f"max |dq| {dq:.1e} (m, rad), Jacobians {dj:.1e} of the largest entry, "
               f"flags {'same' if flags else 'DIFFER'} ({'yes' if agree else 'NO'})")
        if not quick:
            print(f"    end to end (model, setup, solve; table cached) {t_end:.3f} s "
                  f"(goal < 1 s: {'met' if t_end < 1.0 else 'NOT met'}); solve alone "
                  f"{t_fast:.3f} s; linear curving {t_lin * 1e3:.1f} ms (contact / linear "
                  f"{t_fast / t_lin:.0f}x)")
    return ok


def sweep(n_cars: int, n_radii: int, quick: bool) -> bool:
    consist = articss.articulated(n_cars)
    model = lateral_model(consist)
    radii = np.geomspace(150.0, 10000.0, n_radii)
    t_sw, sw = timed(curving_sweep, model, radii, [0.0], contact=PAIR, flange_limit=False)
    t_lim, sw_lim = (None, None) if quick else timed(curving_sweep, model, radii, [0.0],
                                                     contact=PAIR)

    setup = contact_setup(model, PAIR)

    def independent():
        return [curve_contact(None, r, setup=setup, cant_deficiency_m=0.0) for r in radii]

    t_base, ref = timed(independent)
    valid = np.array([r.equilibrium for r in ref])
    flange = np.array([r.flange_contact if r.equilibrium else False for r in ref])
    same = bool(np.array_equal(valid, sw.valid[0])
                and np.array_equal(flange, sw.flange_contact[0]))
    scale = float(np.min(setup.axle_load))
    d_same, d_multi, n_multi, unexplained = 0.0, 0.0, 0, 0
    # the sweep keeps maxima only: its path (largest radius first, each curve from the
    # previous equilibrium) is replayed, untimed, for the coordinates, and held to its maxima
    replay, prev = [None] * radii.size, None
    for j in np.argsort(-radii):
        replay[j] = curve_contact(None, radii[j], setup=setup, cant_deficiency_m=0.0,
                                  start=prev)
        prev = replay[j] if replay[j].equilibrium else prev
    same &= bool(np.allclose([x.max_y if x.equilibrium else np.nan for x in replay],
                             sw.max_y[0], rtol=1e-12, atol=0, equal_nan=True))
    for j, r in enumerate(ref):
        if not r.equilibrium:
            continue
        mine = replay[j]
        dy = float(np.max(np.abs(mine.q[setup.iy] - r.q[setup.iy])))
        if dy <= Y_TOL:
            d_same = max(d_same, dy)
            continue
        both = all(np.max(np.abs(setup.residual(x.q, x.kappa, x.accel)[0])) < 1e-7 * scale
                   for x in (mine, r))
        n_multi += both
        unexplained += not both
        d_multi = max(d_multi, dy)
    d_max = float(np.nanmax(np.abs(sw.max_y[0] - np.array(
        [r.max_y if r.equilibrium else np.nan for r in ref]))))
    agree = same and unexplained == 0
    report(f"{n_cars} cars, sweep of {n_radii} radii 150-{radii[-1]:.0f} m at 0 mm "
           f"({int(valid.sum())} equilibria, {int(flange.sum())} with flange contact); "
           f"baseline: independent solves", None if quick else t_base,
           None if quick else t_sw,
           f"equilibria and flange flags {'same' if same else 'DIFFER'}; wheelset offsets "
           f"within {d_same:.1e} m at {int(valid.sum()) - n_multi - unexplained} radii, "
           f"{n_multi} radii with two verified equilibria (largest offset difference "
           f"{1e3 * d_multi:.3f} mm, of the worst wheelset {1e3 * d_max:.1e} mm), "
           f"{unexplained} unexplained ({'yes' if agree else 'NO'})")
    if not quick:
        print(f"    sweep {t_sw:.2f} s (goal < 10 s: {'met' if t_sw < 10.0 else 'NOT met'}); "
              f"with the radius of first flange contact ({sw_lim.min_radius_m[0]:.1f} m) "
              f"{t_lim:.2f} s ({'met' if t_lim < 10.0 else 'NOT met'})")
    return agree


def main() -> int:
    args = parser(__doc__).parse_args()
    print(machine())
    n = 3 if args.quick else 10
    ok = one_curve(n, args.quick)
    ok &= sweep(n, 8 if args.quick else 50, args.quick)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
