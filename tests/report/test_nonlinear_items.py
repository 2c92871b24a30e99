"""The report item of the linear designs on the nonlinear plant: its numbers are
design.nonlinear_designs', the quick mode says what it leaves out, the section is its own and
the page carries the flags (the quick item's cost is measured in docs/nonlinear.md, not
asserted: timings belong to benchmarks)."""

from __future__ import annotations

import csv

import pytest

from articss.design.nonlinear_plant import nonlinear_designs
from articss.report.nonlinear_items import NONLINEAR_SECTION, add_nonlinear_items
from articss.report.page import render_page
from articss.report.runner import Report


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("nonlinear-report")
    r = Report(out, None, 10, True, 1, None)
    add_nonlinear_items(r)
    r.run()
    assert [it.error for it in r.items] == [None]
    assert {it.section for it in r.items} == {NONLINEAR_SECTION}
    return r, out


def test_quick_item_is_the_design_modules(run):
    r, out = run
    res = r.results["nonlinear-designs"]
    direct = nonlinear_designs(designs=("passive", "LQR"), ramps=False, ride_duration=2.0)
    for a, b in zip(res.rows, direct.rows, strict=True):
        assert a.label == b.label
        assert a.ride_nonlinear_rms == pytest.approx(b.ride_nonlinear_rms, rel=1e-12)
        assert a.ride_linear_rms == pytest.approx(b.ride_linear_rms, rel=1e-12)
        assert a.linear_critical_kmh == pytest.approx(b.linear_critical_kmh, rel=1e-12)
    rows = list(csv.DictReader(open(out / "nonlinear-designs.csv", encoding="utf-8")))
    assert [row["design"] for row in rows] == ["passive", "LQR"]
    assert float(rows[1]["ride_nonlinear_rms"]) == pytest.approx(
        res.row("LQR").ride_nonlinear_rms, rel=1e-9)
    assert r.headline["nonlinear_lqr_critical_kmh"].value is None   # not computed in quick


def test_the_page_says_what_quick_leaves_out(run):
    r, _ = run
    page = render_page(r, 1.0)
    assert "Beyond the report: linear designs on the nonlinear plant" in page
    assert "no ramp-downs" in page and "no H2" in page and "not computed" in page
