"""Independent check of steady curving (articss.curving.steady) on one conventional vehicle.

The equilibrium below is written from scratch in plain numpy, in track-relative coordinates,
without using articss.curving.steady's internals or the lateral model's matrices: only the
parameter values of the consist's elements and the public result (``y_rel``,
``attack_angle``, ``q``/``labels``, ``accel``) are read from articss.

Vehicle (``articss.mixed(["conventional"])``): body (lateral u_c, yaw psi_c, roll phi_c) on
two trucks at +-s_t (frame u_t, psi_t, phi_t), each with wheelsets at +-d (u_w, psi_w). Every
u is the lateral offset from the track centreline under the body's own reference point, every
psi the yaw from the local track tangent (the result's ``y_rel``/``yaw_rel``). Curve of
signed curvature kappa (+1/R to the left, +y).

Curve geometry seen from a body's own tangent frame: the track centreline at distance x
ahead is kappa x^2/2 to the side with heading kappa x. So

* primary lateral (2 k_py, at x = +-d, h4 below the frame cg):
  delta = (u_t + x psi_t + h4 phi_t) - (u_w + kappa x^2/2)
* primary yaw (2 k_px b^2): delta = (psi_w + kappa x) - psi_t
* primary roll (2 k_pz b^2): delta = (Gamma/a) u_w - phi_t (wheelset kinematic roll; the
  "consistent" option: the moment does work on u_w too)
* secondary lateral (k_sy, body point at X = +-s_t, h3 above the frame cg):
  delta = (u_t - h3 phi_t + kappa X^2/2) - (u_c + X psi_c)
* secondary yaw (k_yaw): delta = psi_c - (psi_t + kappa X)
* secondary roll (2 k_sz p^2): delta = phi_c - phi_t

Wheel-rail (linear Kalker, per wheelset; the wheelset rolls at Omega = V/r0 and yaws at the
track's rate kappa V):

* longitudinal creepage of the left/right wheel  -+(a kappa + lambda u/r0); yaw moment
  -2 a f33 (a kappa + lambda u/r0)
* lateral creepage xi_y = -psi_w (the relative lateral velocity is zero in steady state)
* spin creepage xi_sp = kappa - Delta u/(a r0) (yaw rate over V minus the contact-angle part)
* lateral force 2(-f11 xi_y - f12 xi_sp) - W (Delta + Gamma)/a u (normal-force resultant with
  the kinematic roll, the gravitational stiffness); yaw moment 2(f12 xi_y - f22 xi_sp)

Every mass carries the in-plane load -m a_u toward the outside of the curve,
a_u = g h_d / cant_base. Dampers carry nothing (constant deflections); the gyroscopic roll
moment needs a speed and is left out (the curve is given by its cant deficiency only).
"""

import numpy as np
import pytest

import articss

G = 9.81  # m/s^2


def _independent(consist, radius, cant_deficiency, direction="left", cant_base=1.5):
    """Solve the steady-curving equilibrium of a one-vehicle conventional consist.

    Returns a dict label -> value in articss's label spelling (for comparison only).
    """
    (car,) = consist.cars
    cv = car.values
    trucks = consist.trucks
    kappa = (1.0 if direction == "left" else -1.0) / radius
    a_u = G * cant_deficiency / cant_base * np.sign(kappa)

    names = []
    for t in trucks:
        names += [f"{t.name}.ws1.y", f"{t.name}.ws1.yaw", f"{t.name}.ws2.y", f"{t.name}.ws2.yaw",
                  f"{t.name}.y", f"{t.name}.yaw", f"{t.name}.roll"]
    names += [f"{car.name}.y", f"{car.name}.yaw", f"{car.name}.roll"]
    ix = {nm: i for i, nm in enumerate(names)}
    n = len(names)
    K = np.zeros((n, n))
    f = np.zeros(n)

    def spring(k, row, d0):
        # energy k/2 (J q + d0)^2: K += k J J^T, f -= k J d0
        J = np.zeros(n)
        for nm, c in row.items():
            J[ix[nm]] += c
        K[:] += k * np.outer(J, J)
        f[:] -= k * J * d0

    uc, pc, rc = f"{car.name}.y", f"{car.name}.yaw", f"{car.name}.roll"
    f[ix[uc]] -= cv["m_c"] * a_u
    for t in trucks:
        v = t.values
        # the truck ahead of the body (its rear car is the body) sits at +s_f
        X = car.s_f if t.rear_car == car.number else -car.s_r
        ut, pt, rt = f"{t.name}.y", f"{t.name}.yaw", f"{t.name}.roll"
        f[ix[ut]] -= v["m_t"] * a_u
        spring(cv["k_sy"], {ut: 1.0, rt: -v["h3"], uc: -1.0, pc: -X}, kappa * X**2 / 2)
        spring(cv["k_yaw"], {pc: 1.0, pt: -1.0}, -kappa * X)
        spring(2 * cv["k_sz"] * v["p"] ** 2, {rc: 1.0, rt: -1.0}, 0.0)
        a, r0, lam = v["a"], v["r0"], v["conicity"]
        dlt, gam, w = v["delta"], v["gamma"], v["w_app"]
        f11, f12, f22, f33 = v["f11"], v["f12"], v["f22"], v["f33"]
        b2 = v["b"] ** 2
        for k, x in ((1, v["d_f"]), (2, -v["d_r"])):
            uw, pw = f"{t.name}.ws{k}.y", f"{t.name}.ws{k}.yaw"
            iu, ip = ix[uw], ix[pw]
            f[iu] -= v["m_w"] * a_u
            spring(2 * v["k_py"], {ut: 1.0, pt: x, rt: v["h4"], uw: -1.0}, -kappa * x**2 / 2)
            spring(2 * v["k_px"] * b2, {pw: 1.0, pt: -1.0}, kappa * x)
            spring(2 * v["k_pz"] * b2, {uw: gam / a, rt: -1.0}, 0.0)
            # wheel-rail forces F = F_u u + F_p psi + F_0 appear in K q = f as -F_u, -F_p, +F_0
            # lateral: 2 f11 psi - 2 f12 (kappa - dlt u/(a r0)) - w (dlt + gam)/a u
            K[iu, ip] -= 2 * f11
            K[iu, iu] -= 2 * f12 * dlt / (a * r0) - w * (dlt + gam) / a
            f[iu] += -2 * f12 * kappa
            # yaw: -2 a f33 (a kappa + lam u/r0) - 2 f12 psi - 2 f22 (kappa - dlt u/(a r0))
            K[ip, iu] -= -2 * a * f33 * lam / r0 + 2 * f22 * dlt / (a * r0)
            K[ip, ip] -= -2 * f12
            f[ip] += -2 * a * a * f33 * kappa - 2 * f22 * kappa
    q = np.linalg.solve(K, f)
    return dict(zip(names, q, strict=True)), np.linalg.cond(K)


def _params(**over):
    return articss.load_parameters(overrides=over) if over else articss.load_parameters()


def _curve_both(consist, radius, h_d, direction="left"):
    res = articss.curve(articss.lateral_model(consist), radius, cant_deficiency_m=h_d,
                        direction=direction)
    mine, cond = _independent(consist, radius, h_d, direction,
                              cant_base=_params().values["cant_base"])
    return res, mine, cond


def _max_rel_diff(res, mine):
    """Largest |articss - independent| per kind (y, yaw, roll) over the largest |value| of
    that kind, for the wheelsets' y_rel and attack angle and for every coordinate."""
    q = dict(zip(res.labels, res.q, strict=True))
    out = {}
    for kind in ("y", "yaw", "roll"):
        keys = [k for k in mine if k.endswith("." + kind)]
        ref = np.array([mine[k] for k in keys])
        out[kind] = np.max(np.abs(np.array([q[k] for k in keys]) - ref)) / np.max(np.abs(ref))
    sgn = 1.0 if res.direction == "left" else -1.0
    ys = np.array([mine[f"{w.name}.y"] for w in res.wheelsets])
    att = np.array([-sgn * mine[f"{w.name}.yaw"] for w in res.wheelsets])
    out["y_rel"] = np.max(np.abs([w.y_rel for w in res.wheelsets] - ys)) / np.max(np.abs(ys))
    out["attack"] = (np.max(np.abs([w.attack_angle for w in res.wheelsets] - att))
                     / np.max(np.abs(att)))
    return out


def _roundoff(cond):
    # Both sides solve a 17x17 linear system (cond(K) ~ 2e2 here); the round-off bound is
    # ~cond(K) * eps relative to the largest entry of each kind. 1e-10 leaves a margin of
    # 1e3 over that bound and is 1e6 below the smallest term of the equations that matters
    # (the wheelset roll inertia's 8.5e-5, below).
    return max(1e-10, 100 * cond * np.finfo(float).eps)


RADII = (2000.0, 8000.0)
DIRECTIONS = ("left", "right")
# Spurious in-plane load of articss: I_wx (Gamma/a)^2 per wheelset (1.82 kg, see below).
NO_WX = pytest.mark.filterwarnings("ignore::articss.parameters.ParameterScaleWarning")


@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("direction", DIRECTIONS)
def test_zero_cant_deficiency_agrees_to_roundoff(radius, direction):
    # Pure curvature: every geometric, creep, spin, gravitational-stiffness and suspension
    # term of the two models.
    res, mine, cond = _curve_both(articss.mixed(["conventional"]), radius, 0.0, direction)
    diff = _max_rel_diff(res, mine)
    assert max(diff.values()) < _roundoff(cond), diff


@NO_WX
@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("h_d", [0.05, 0.10])
@pytest.mark.parametrize("direction", DIRECTIONS)
def test_cant_deficiency_agrees_to_roundoff_without_wheelset_roll_inertia(radius, h_d,
                                                                           direction):
    # With the wheelset roll inertia made negligible (i_wx = 1e-9 kg m^2: its term is then
    # 6e-17 of the lateral load) the unbalanced-acceleration loads agree to round-off too.
    consist = articss.mixed(["conventional"], _params(i_wx=1e-9))
    res, mine, cond = _curve_both(consist, radius, h_d, direction)
    diff = _max_rel_diff(res, mine)
    assert max(diff.values()) < _roundoff(cond), diff


def _roll_inertia_share(consist):
    """Spurious lateral mass of articss (sum of I_wx (Gamma/a)^2) over the vehicle's mass."""
    (car,) = consist.cars
    m = car.values["m_c"] + sum(t.values["m_t"] + 2 * t.values["m_w"] for t in consist.trucks)
    extra = sum(2 * t.values["i_wx"] * (t.values["gamma"] / t.values["a"]) ** 2
                for t in consist.trucks)
    return extra / m


@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("h_d", [0.05, 0.10])
def test_baseline_discrepancy_is_the_wheelset_roll_inertia(radius, h_d):
    # With the baseline i_wx the two differ by the in-plane load articss puts on each
    # wheelset's roll inertia, I_wx (Gamma/a)^2 a_u (1.82 kg x a_u; 8.5e-5 of the vehicle's
    # 86 t). It redistributes a fraction ~ that share of the lateral load, so every
    # difference is below a few times the share (measured: 7.0e-5 of the largest yaw and
    # attack, 2.0e-5 of the largest y_rel at 8000 m, 50 mm).
    consist = articss.mixed(["conventional"])
    share = _roll_inertia_share(consist)
    assert share == pytest.approx(8.47e-5, rel=1e-3)
    res, mine, _ = _curve_both(consist, radius, h_d)
    diff = _max_rel_diff(res, mine)
    assert max(diff.values()) < 3 * share, diff


# This found a defect, now mended: articss.curving.steady put the unbalanced acceleration on the
# wheelset roll inertia I_wx (Gamma/a)^2 that the lateral model's M carries on y_w with
# gyroscopic='complete'; the wheelset's roll relative to the track is constant in steady
# curving, so that inertia carries no load (curving._roll_inertia_load).
@pytest.mark.parametrize("radius, h_d", [(8000.0, 0.05), (2000.0, 0.10)])
def test_baseline_cant_deficiency_agrees_to_roundoff(radius, h_d):
    res, mine, cond = _curve_both(articss.mixed(["conventional"]), radius, h_d)
    diff = _max_rel_diff(res, mine)
    assert max(diff.values()) < _roundoff(cond), diff


def test_unbalanced_acceleration_definition():
    res = articss.curve(articss.mixed(["conventional"]), 3000.0, cant_deficiency_m=0.08)
    assert res.accel == pytest.approx(G * 0.08 / _params().values["cant_base"], rel=1e-12)


@pytest.mark.parametrize("radius", RADII)
def test_rigid_bogie_limit_both_models(radius):
    # Wickens (2003): y = -(r0 kappa/lambda)(a + f11 d^2/(a f33)), attack +-d/R (leading
    # wheelset toward the outer rail), d the half wheelbase, with stiff primary lateral and
    # yaw, no body yaw moment (k_yaw = 0), zero cant deficiency, f12 = f22 = Delta = Gamma = 0.
    # Finite stiffness leaves ~ creep/primary stiffness, (2 a^2 f33)/(2 k_px b^2 x 1e6) ~ 1e-6.
    b = _params().values
    p = _params(k_px=b["k_px"] * 1e6, k_py=b["k_py"] * 1e6, f12=0.0, f22=0.0, delta=0.0,
                gamma=0.0, **{"conventional.k_yaw": 0.0})
    consist = articss.mixed(["conventional"], p)
    v = consist.trucks[0].values
    kappa = 1.0 / radius
    d = v["d_f"]
    y_exact = -(v["r0"] * kappa / v["conicity"]) * (v["a"] + v["f11"] * d**2 / (v["a"] * v["f33"]))
    res, mine, _ = _curve_both(consist, radius, 0.0)
    for w in res.wheelsets:
        attack = (d if w.name.endswith("ws1") else -d) / radius
        assert mine[f"{w.name}.y"] == pytest.approx(y_exact, rel=1e-5)
        assert -mine[f"{w.name}.yaw"] == pytest.approx(attack, rel=1e-5)
        assert w.y_rel == pytest.approx(y_exact, rel=1e-5)
        assert w.attack_angle == pytest.approx(attack, rel=1e-5)


def test_soft_primary_pure_rolling_both_models():
    # Very soft primary (1e-6 x): each wheelset alone; with f12 = f22 = 0 its yaw equation
    # gives pure rolling y = -a r0 kappa / lambda; the residual primary yaw spring against the
    # rolling-radius moment, 2 k_px b^2 1e-6 kappa d / (2 a f33 lambda/r0 * y) ~ 1e-5, shifts it.
    b = _params().values
    p = _params(k_px=b["k_px"] * 1e-6, k_py=b["k_py"] * 1e-6, f12=0.0, f22=0.0)
    consist = articss.mixed(["conventional"], p)
    v = consist.trucks[0].values
    radius = 4000.0
    y_exact = -v["a"] * v["r0"] / (v["conicity"] * radius)
    res, mine, cond = _curve_both(consist, radius, 0.0)
    for w in res.wheelsets:
        assert mine[f"{w.name}.y"] == pytest.approx(y_exact, rel=1e-4)
        assert w.y_rel == pytest.approx(mine[f"{w.name}.y"], rel=1e-9)


def test_independent_model_scales_with_curvature_and_vanishes_on_straight_track():
    consist = articss.mixed(["conventional"])
    q1, _ = _independent(consist, 1e3, 0.0)
    q2, _ = _independent(consist, 1e12, 0.0)
    for k in q1:
        assert q2[k] * 1e12 == pytest.approx(q1[k] * 1e3, rel=1e-9)
    assert max(abs(x) for x in q2.values()) < 1e-10


@pytest.mark.parametrize("gyroscopic", ["report", "none"])
def test_other_gyroscopic_options_agree_to_roundoff(gyroscopic):
    # Only gyroscopic="complete" puts I_wx (Gamma/a)^2 into M: without it the baseline
    # agrees to round-off at any cant deficiency, so today the zero-speed curving result
    # depends on the gyroscopic option (by the spurious term alone).
    consist = articss.mixed(["conventional"])
    model = articss.lateral_model(consist, gyroscopic=gyroscopic)
    for radius, h_d in ((8000.0, 0.05), (2000.0, 0.10)):
        res = articss.curve(model, radius, cant_deficiency_m=h_d)
        mine, cond = _independent(consist, radius, h_d,
                                  cant_base=_params().values["cant_base"])
        diff = _max_rel_diff(res, mine)
        assert max(diff.values()) < _roundoff(cond), diff
