"""Long-train limit from the unit cell (articss.stability.long_train): extraction, pinch point,
Bloch."""

import numpy as np
import pytest

import articss
from articss import LateralOptions
from articss.stability import long_train as longtrain
from articss.stability.long_train import cell_indices, long_train_limit, unit_cell
from articss.stability.newton import track_critical_speed
from articss.stability.scaling import skin_rate


@pytest.fixture(scope="module")
def limit():
    return long_train_limit()


@pytest.fixture(scope="module")
def finite(limit):
    """Tracked critical speeds of 50-, 100- and 200-car baseline trains from the limit."""
    out = {}
    for n in (50, 100, 200):
        model = articss.lateral_model(articss.articulated(n))
        out[n] = (model, track_critical_speed(model, limit.speed_kmh, limit.frequency_hz))
    return out


@pytest.mark.parametrize("model", ["II", "I"])
def test_cell_blocks_rebuild_the_inner_rows_of_a_finite_train(model):
    n = 7
    lat = articss.lateral_model(articss.articulated(n, model=model))
    cell = unit_cell(model=model, n_cars=n)
    tri = cell.tridiagonal(n)
    # Cell layout k (0-based) <-> the model's coordinates of truck k+1, joint k+1, car k+1.
    order = np.concatenate([cell_indices(lat, k) for k in range(1, n + 1)])
    inner = slice(9 * 2, 9 * 5)  # cells 3..5: their neighbours are inner cells too
    for key, a in lat.sparse_matrices().items():
        a = a.toarray()
        rows = a[order[inner]]
        # Nothing outside the cell rows' three blocks, and the blocks are the cell's.
        assert np.array_equal(np.delete(rows, order, axis=1), np.zeros((27, a.shape[0] - 63)))
        np.testing.assert_allclose(rows[:, order], tri[key].toarray()[inner], rtol=1e-13,
                                   atol=0, err_msg=key)
        # The end cells differ (end trucks, end cars): the rows of cell 1 are not the cell's.
    m = lat.sparse_matrices()["K0"].toarray()
    assert not np.allclose(m[np.ix_(order[:9], order[:18])], tri["K0"].toarray()[:9, :18])


def test_cell_is_the_same_for_both_models_and_couplings_are_transposed():
    a, b = unit_cell(model="II"), unit_cell(model="I")
    for key in a.blocks:
        for x, y in zip(a.blocks[key], b.blocks[key], strict=True):
            np.testing.assert_array_equal(x, y)
        # Couplings are symmetric (suspension elements); the cell itself is not (creep).
        np.testing.assert_array_equal(a.blocks[key][2], a.blocks[key][0].T)
    assert not np.allclose(a.blocks["K0"][1], a.blocks["K0"][1].T)
    assert a.length_m == pytest.approx(21.6)


def test_non_periodic_consist_is_refused():
    params = articss.load_parameters(overrides={"car.4.m_c": 30000.0})
    with pytest.raises(ValueError, match="not periodic"):
        unit_cell(params)


def test_limit_values(limit):
    # Measured with the default (complete) gyroscopic terms: pinch 311.441 km/h, 1.539 Hz,
    # 0.0158 1/m (eq. 2-7's one-sided form gives the issue's 311.017: test below).
    assert limit.speed_kmh == pytest.approx(311.4406, abs=1e-3)
    assert limit.frequency_hz == pytest.approx(1.5393, abs=1e-3)
    assert limit.spatial_rate_per_m == pytest.approx(0.01582, abs=1e-4)
    assert limit.grows_towards == "rear"
    assert limit.gbz_checked and limit.gbz_gap_min > 0
    assert limit.iterations <= 8
    # A genuine double root: the two middle roots coincide at the answer.
    za, zb = longtrain._middle_pair(limit.cell, 2j * np.pi * limit.frequency_hz,
                                    limit.speed_kmh / 3.6)
    assert abs(za - zb) < 1e-5 * abs(za)
    assert abs(limit.pinch_z) == pytest.approx(np.exp(limit.spatial_rate_per_m * 21.6))


def test_limit_of_the_report_gyroscopic_form():
    # eq. 2-7's one-sided gyroscopic term (the default before issue 12): the issue's numbers;
    # the complete pair and the roll inertia add 0.42 km/h to the bulk onset.
    lim = long_train_limit(check=False, options={"gyroscopic": "report"})
    assert lim.speed_kmh == pytest.approx(311.0168, abs=1e-3)
    assert lim.bloch_speed_kmh == pytest.approx(292.001, abs=0.01)
    lim_none = long_train_limit(check=False, options=LateralOptions(gyroscopic="none"))
    assert lim_none.speed_kmh < lim.speed_kmh < long_train_limit(check=False).speed_kmh


def test_bloch_onset_is_below_the_pinch_point(limit):
    assert limit.bloch_speed_kmh == pytest.approx(292.413, abs=0.01)
    assert limit.bloch_speed_kmh < limit.speed_kmh - 15
    # Between the two: the ring is unstable (convective instability) ...
    v = 0.5 * (limit.bloch_speed_kmh + limit.speed_kmh) / 3.6
    assert longtrain._bloch_abscissa(limit.cell, v)[0] > 0
    # ... while the open-chain limit spectrum does not reach the axis: the middle roots keep
    # distinct moduli along it.
    w = 2 * np.pi * np.linspace(0.05, 4.0, 80)
    assert min(longtrain._gap(limit.cell, x, v) for x in w) > 0.05


def test_finite_trains_approach_the_limit_from_above_as_one_over_n_squared(limit, finite):
    v = {n: r.speed_kmh for n, (_, r) in finite.items()}
    assert all(r.converged for _, r in finite.values())
    d = {n: v[n] - limit.speed_kmh for n in v}
    assert 0 < d[200] < d[100] < d[50]
    assert d[100] < 0.05  # the limit is within 0.05 km/h of a 100-car train
    # ~1/n^2: halving the distance to the limit takes ~4x (measured 4.45, 4.23).
    assert 3.5 < d[50] / d[100] < 5.0
    assert 3.5 < d[100] / d[200] < 5.0
    # Measured values (the package's sparse search: 311.49, 311.45 km/h).
    assert v[100] == pytest.approx(311.4882, abs=1e-3)
    assert v[200] == pytest.approx(311.4519, abs=1e-3)


def test_limit_rate_is_the_skin_rate_of_the_long_train_mode(limit, finite):
    from articss.stability.scaling import dof_positions

    model, r = finite[200]
    assert r.largest_element == "truck200.y"  # the rear end: the mode grows rearwards
    # Slope of log|truck k lateral| over the middle of the train (the sin(pi k / n) envelope
    # of a finite chain bends it near the ends); the front is ~1e-30 of the rear, resolved
    # because the tracker works in the scaled coordinates.
    ks = np.arange(60, 141)
    amp = np.abs([r.mode_shape[model.dof_index(f"truck{k}.y")] for k in ks])
    x = np.array([model.consist.truck(k).x for k in ks])
    assert np.polyfit(x, np.log(amp), 1)[0] == pytest.approx(limit.spatial_rate_per_m, rel=0.02)
    # The package's weighted estimate over the whole vector sees the envelope too.
    assert 0.5 * limit.spatial_rate_per_m < skin_rate(r.mode_shape, dof_positions(model))


def test_100_cars_against_the_sparse_search(limit, finite):
    model, r = finite[100]
    # Today's search in a +-1 km/h window (the full 100-car search takes tens of seconds).
    ref = articss.critical_speed(model, vmin_kmh=limit.speed_kmh, vmax_kmh=limit.speed_kmh + 1,
                                 method="sparse", first_crossing_only=True)
    assert not ref.unstable_at_vmin
    assert abs(ref.speed_kmh - limit.speed_kmh) < 0.05
    assert abs(ref.speed_kmh - r.speed_kmh) < 0.01


def test_random_parameters_finite_trains_approach_the_limit():
    rng = np.random.default_rng(12)
    params = articss.load_parameters(
        conicity=float(rng.uniform(0.02, 0.05)), c_jtm=float(2.4e5 * rng.uniform(0.5, 2)),
        c_jtf=float(2.4e5 * rng.uniform(0.5, 2)), k_py=float(3.92e6 * rng.uniform(0.6, 1.5)))
    lim = long_train_limit(params)
    assert lim.gbz_checked and lim.bloch_speed_kmh < lim.speed_kmh
    assert lim.speed_kmh == pytest.approx(277.6566, abs=1e-3)  # measured
    d = {}
    for n in (100, 200):
        model = articss.lateral_model(articss.articulated(n, params=params))
        r = track_critical_speed(model, lim.speed_kmh, lim.frequency_hz)
        assert r.converged
        d[n] = r.speed_kmh - lim.speed_kmh
    assert 0 < d[200] < d[100]
    assert 3.5 < d[100] / d[200] < 5.0  # measured 4.31


def test_rough_ring_onset_changes_only_the_start():
    # the tracker's rough Bloch onset (0.5 km/h, 21 theta points) starts the same pinch point
    fine = long_train_limit(check=False)
    rough = long_train_limit(check=False, bloch_tol_kmh=0.5)
    assert rough.speed_kmh == pytest.approx(fine.speed_kmh, abs=1e-6)
    assert rough.frequency_hz == pytest.approx(fine.frequency_hz, abs=1e-8)
    assert abs(rough.bloch_speed_kmh - fine.bloch_speed_kmh) < 0.5
    with pytest.raises(ValueError, match="bloch_tol_kmh"):
        long_train_limit(check=False, bloch_tol_kmh=0.0)
