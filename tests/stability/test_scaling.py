"""The skin effect of long consists and the similarity scaling of the sparse search."""

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

import articss
from articss.checks import KMH
from articss.stability.engines import SparseSpectrum
from articss.stability.scaling import dof_positions, scale_matrices, skin_rate, unscale_vector


def _model(n):
    return articss.lateral_model(articss.articulated(n))


def _first_order_eigs(mats, V):
    M, K = mats["M"].toarray(), mats["K0"].toarray()
    C = (mats["C0"] + mats["C1"] / V + mats["C2"] * V).toarray()
    n = len(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return np.sort_complex(sla.eigvals(A))


def test_positions_follow_the_bodies():
    m = _model(3)
    x = dof_positions(m)
    c = m.consist
    assert len(x) == m.n_dof
    for t in c.trucks:
        assert x[m.dof_index(f"{t.name}.ws1.y")] == t.x == x[m.dof_index(f"{t.name}.roll")]
    for j in c.joints:
        assert x[m.dof_index(f"{j.name}.y")] == j.x
    assert x[m.dof_index("car2.roll")] == c.car(2).x_cg
    assert np.all(np.diff([t.x for t in c.trucks]) > 0)  # rearwards


def test_positions_of_a_mixed_consist():
    m = articss.lateral_model(articss.mixed(["conventional", 2]))
    x = dof_positions(m)
    assert np.all(np.isfinite(x)) and len(x) == m.n_dof
    assert x[m.dof_index("conv1.y")] < x[m.dof_index("car1.roll")]


@pytest.mark.parametrize("beta", [0.0, 0.02, -0.05])
def test_scaling_is_a_similarity(beta):
    m = _model(3)
    mats = m.sparse_matrices()
    x = dof_positions(m)
    scaled = scale_matrices(mats, x, beta)
    d = np.exp(beta * x)
    for key in mats:  # entry by entry, exactly D^-1 A D
        np.testing.assert_allclose(scaled[key].toarray(),
                                   mats[key].toarray() * d[None, :] / d[:, None], rtol=1e-13)
    V = 300 * KMH
    np.testing.assert_allclose(_first_order_eigs(scaled, V), _first_order_eigs(mats, V),
                               rtol=1e-8, atol=1e-8)


def test_skin_rate_of_an_exponential():
    rng = np.random.default_rng(1)
    x = np.repeat(np.arange(30) * 18.7, 3)  # 30 bodies of 3 coordinates each
    units = np.tile([1.0, 0.3, 0.05], 30)  # components of one body in different units
    vec = units * np.exp(0.02 * x) * np.exp(1j * rng.uniform(0, 6, x.size))
    assert skin_rate(vec, x) == pytest.approx(0.02, rel=1e-9)
    assert skin_rate(np.conj(vec[::-1]), x) == pytest.approx(-0.02, rel=1e-9)
    assert skin_rate(units + 0j, x) == 0.0
    assert skin_rate(np.zeros(x.size), x) == 0.0


def test_unscale_vector_inverts_the_scaling():
    x = np.linspace(0.0, 3000.0, 200)
    v = np.exp(0.015 * (x - 3000.0)) * (1 + 0.5j)  # a rear-end mode, largest entry at x=3000
    beta = 0.015
    back = unscale_vector(v / np.exp(beta * x), x, beta)
    np.testing.assert_allclose(back, v / np.abs(v).max(), rtol=1e-9, atol=1e-300)
    assert np.abs(back).max() == pytest.approx(1.0)


def _top_eigs(model, beta, vk=311.0, w=9.75, k=12):
    eng = SparseSpectrum(model)
    M, K, C0, C1, C2 = eng._scaled(beta)
    V = vk * KMH
    C = C0 + C1 / V + C2 * V
    sigma = 0.5 + 1j * w
    nu = spla.eigs(eng._shift_solve(sigma, M, C, K), k=k, ncv=60, which="LM", tol=1e-10,
                   v0=np.ones(2 * eng.n, complex), return_eigenvectors=False)
    lam = sigma + 1 / nu
    return lam[np.argsort(-lam.real)], eng, (M, C, K)


def _condition(eng, lam, M, C, K):
    """Eigenvalue condition number |lam|^-1 ||Q|| ||p|| ||q|| / |p^H Q'(lam) q| in the given
    basis, from the null vectors of Q(lam) (inverse iteration on one sparse LU)."""
    ls = lam + 1e-9 * (1 + abs(lam)) * (1 + 1j)
    Q = (ls * ls * M + ls * C + K).tocsc()
    lu = spla.splu(Q)
    b = np.ones(eng.n, complex)
    q, p = lu.solve(lu.solve(b)), lu.solve(lu.solve(b, trans="H"), trans="H")
    q, p = q / np.linalg.norm(q), p / np.linalg.norm(p)
    return spla.norm(Q, 1) / abs(lam) / abs(p.conj() @ ((2 * lam * M + C) @ q))


def test_long_consist_hunting_modes_need_the_scaling():
    """150 cars at 311.4 km/h (the limit is 311.44): the hunting band is gauge invariant once
    scaled (two different rates give the same eigenvalues to 1e-7), and its rightmost
    eigenvalue's condition number falls from astronomically large to that of a short
    consist."""
    m = _model(150)
    a, eng, mats_a = _top_eigs(m, 0.012, vk=311.4)
    b, _, _ = _top_eigs(m, 0.020, vk=311.4)
    np.testing.assert_allclose(a[:4], b[:4], atol=1e-7)
    assert -1e-3 < a[0].real < 0  # just stable, as the 100- and 200-car searches say
    _, _, mats_0 = _top_eigs(m, 0.0, vk=311.4, k=2)
    assert _condition(eng, a[0], *mats_0) > 1e12
    assert _condition(eng, a[0], *mats_a) < 1e6


def test_search_scales_the_hunting_band_only():
    m = _model(60)
    eng = SparseSpectrum(m)
    eng(311.0, 1e-7)
    assert 0.008 < eng.beta[9.75] < 0.03  # hunting: right vectors at the rear
    assert abs(eng.beta[0.75]) * eng.length < 20  # car-body band: (nearly) reciprocal


def test_short_consists_are_never_scaled():
    m = _model(10)
    eng = SparseSpectrum(m)
    eng(320.0, 1e-7)
    assert set(eng.beta.values()) == {0.0}


def test_dense_solves_of_long_consists_warn(monkeypatch):
    import warnings

    from articss.stability import scaling as skin
    from articss.stability import search as stability

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # the "auto" limit of the dense method: silent
        skin.warn_if_ill_conditioned(_model(55), "x")
    with pytest.warns(RuntimeWarning, match="skin effect"):
        skin.warn_if_ill_conditioned(_model(80), "x")
    monkeypatch.setattr(skin, "SKIN_WARN_LENGTH", 1.0 / 0.015)  # 10 cars stand in
    m = _model(10)
    with pytest.warns(RuntimeWarning, match="method='dense'"):
        stability.critical_speed(m, method="dense", first_crossing_only=True)
    with pytest.warns(RuntimeWarning, match="modes"):
        articss.modes(m, 80.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        stability.critical_speed(m, method="sparse", vmin_kmh=300, vmax_kmh=330)


def test_bad_input_is_refused():
    m = _model(2)
    mats, x = m.sparse_matrices(), dof_positions(m)
    with pytest.raises(ValueError, match="beta must be finite"):
        scale_matrices(mats, x, float("nan"))
    with pytest.raises(ValueError, match="positions are for"):
        scale_matrices(mats, x[:-1], 0.01)
    with pytest.raises(ValueError, match="finite numbers"):
        skin_rate(np.ones(3), np.array([0.0, np.inf, 1.0]))
    with pytest.raises(ValueError, match="coordinate positions"):
        unscale_vector(np.ones(4), x, 0.01)


def test_studies_refuse_a_bad_step():
    from articss.studies import sweeps as studies

    with pytest.raises(ValueError, match="step_kmh"):
        studies.sweep("conicity", [0.03], step_kmh=-60.0, n_jobs=1)


def test_sparse_search_warns_when_rounding_could_flip_a_mode(monkeypatch):
    """An eigenvalue whose condition estimate is large enough for rounding to carry it across
    the axis is reported, not silently trusted (here the estimate is forced)."""
    from articss.stability import engines
    from articss.stability import search as stability

    orig = engines._quadratic_derivative

    def forced(*a):
        dl, q, _ = orig(*a)
        return dl, q, 1e30

    monkeypatch.setattr(engines, "_quadratic_derivative", forced)
    with pytest.warns(RuntimeWarning, match="ill-conditioned in its shift's scaling"):
        stability.critical_speed(_model(3), method="sparse", vmin_kmh=250, vmax_kmh=350)
