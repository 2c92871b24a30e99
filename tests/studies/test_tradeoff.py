"""The one trade-off type (articss.studies.tradeoff): the Pareto front of two criteria over a
grid of two design parameters, checked against a brute-force definition of dominance."""

import itertools

import numpy as np
import pytest

from articss.studies.tradeoff import Tradeoff, grid_indices, pareto_front, pareto_mask


def _brute_front(hi, lo, valid):
    pts = [ij for ij in itertools.product(*map(range, hi.shape))
           if valid[ij] and np.isfinite(lo[ij]) and np.isfinite(hi[ij])]
    return {a for a in pts
            if not any(hi[b] >= hi[a] and lo[b] <= lo[a] and (hi[b] > hi[a] or lo[b] < lo[a])
                       for b in pts)}


@pytest.mark.parametrize("seed", range(5))
def test_pareto_front_is_the_non_dominated_set(seed):
    rng = np.random.default_rng(seed)
    hi = np.round(rng.uniform(250, 400, (5, 4)), 0)  # ties on purpose
    lo = rng.uniform(0.1, 1.0, (5, 4))
    lo[rng.random((5, 4)) < 0.15] = np.nan  # e.g. unstable at the ride speed
    valid = rng.random((5, 4)) > 0.2        # e.g. flange contact
    front = pareto_front(hi, lo, valid)
    assert set(front) == _brute_front(hi, lo, valid)
    assert [hi[ij] for ij in front] == sorted(hi[ij] for ij in front)
    assert set(pareto_front(hi, lo)) == _brute_front(hi, lo, np.ones_like(valid))


def test_pareto_mask_small_case():
    f = np.array([[1, 5], [2, 2], [3, 3], [5, 1], [np.nan, 0]])
    assert pareto_mask(f).tolist() == [True, True, False, True, False]


def test_grid_indices():
    assert grid_indices("all", (), (2, 2)) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert grid_indices("pareto", [[1, 0]], (2, 2)) == [(1, 0)]
    with pytest.raises(ValueError, match="which"):
        grid_indices("front", (), (2, 2))


def test_points_and_extremes_of_a_tradeoff_built_directly():
    hi = np.array([[300.0, 340.0], [330.0, 310.0]])
    lo = np.array([[0.2, 0.5], [0.3, 0.1]])
    valid = np.array([[True, True], [True, False]])
    tr = Tradeoff(("a", "b"), ("N/m", "N s/m"), (np.array([1.0, 2.0]), np.array([5.0, 6.0])),
                  ("vc", "rms"), ("stability", "ride"), {"vc": hi, "rms": lo, "ok": valid},
                  valid, pareto_front(hi, lo, valid), {"a": 1.0, "b": 5.0}, {}, "title")
    assert tr.shape == (2, 2)
    assert tr.pareto == ((0, 0), (1, 0), (0, 1))  # (1, 1) is best on both but invalid
    pts = tr.points()
    assert pts[0] == {"a": 1.0, "b": 5.0, "vc": 300.0, "rms": 0.2, "ok": True}
    assert len(tr.points("all")) == 4 and isinstance(tr.points("all")[3]["ok"], bool)
    ext = tr.extremes()
    assert ext["stability"]["vc"] == 340.0 and ext["ride"]["rms"] == 0.2
