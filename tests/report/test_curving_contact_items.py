"""The report's items of curving on real wheels and rails: their numbers are the contact
curving's (recomputed here independently of the run), and the flags and limits reach the page
and the CSV files consistently with the values beside them."""

from __future__ import annotations

import csv
import io
import math
import re

import pytest

import articss
from articss.curving.contact import contact_setup, curve_contact, min_radius_no_flange_contact
from articss.models.lateral import lateral_model
from articss.report.curving_contact_items import (
    CONTACT_CURVES,
    CONTACT_PAIR,
    CONTACT_SECTION,
    add_contact_curving_items,
)
from articss.report.page import render_page
from articss.report.runner import Report


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("contact-report")
    r = Report(out, None, 10, True, 1, None)
    add_contact_curving_items(r)
    r.run()
    return r, out


@pytest.fixture(scope="module")
def setup():
    # quick mode: a 3-car consist on the baseline parameters
    return contact_setup(lateral_model(articss.articulated(3)), CONTACT_PAIR)


def _csv(out, name):
    return list(csv.DictReader(io.StringIO((out / f"{name}.csv").read_text())))


def test_items_run_in_their_section(run):
    r, out = run
    assert [it.error for it in r.items] == [None] * 4
    assert {it.section for it in r.items} == {CONTACT_SECTION}
    for name in ("curving-contact", "curving-contact-sweep", "curving-contact-tradeoff"):
        assert (out / f"{name}.svg").stat().st_size > 1000


def test_headline_numbers_are_the_contact_curving(run, setup):
    r, _ = run
    gentle = curve_contact(None, 4000.0, setup=setup, cant_deficiency_m=0.0)
    sharp = curve_contact(None, 600.0, setup=setup, cant_deficiency_m=0.1)
    assert gentle.equilibrium and sharp.equilibrium
    assert r.headline["contact_4000_max_y_mm"].value == pytest.approx(1e3 * gentle.max_y,
                                                                       rel=1e-6)
    assert r.headline["contact_600_max_y_over_q"].value == pytest.approx(sharp.max_y_over_q,
                                                                         rel=1e-6)
    # the sweep brackets the limit from its own grid; both searches stop at tol = 1e-3
    lim = min_radius_no_flange_contact(setup, cant_deficiency_m=0.0)
    r_min = r.headline["contact_min_radius_m"].value
    assert r_min == pytest.approx(lim.radius_m, rel=3e-3)
    # and it is a flange-contact boundary: touching 3 % inside it, clear 3 % outside
    assert curve_contact(None, 0.97 * r_min, setup=setup, cant_deficiency_m=0.0).flange_contact
    assert not curve_contact(None, 1.03 * r_min, setup=setup,
                             cant_deficiency_m=0.0).flange_contact


def test_curve_csv_holds_every_wheelset_with_consistent_flags(run, setup):
    _, out = run
    rows = _csv(out, "curving-contact")
    n_ws = len(setup.names)
    assert len(rows) == len(CONTACT_CURVES) * n_ws
    sharp = curve_contact(None, 600.0, setup=setup, cant_deficiency_m=0.1)
    mine = [x for x in rows if float(x["radius_m"]) == 600.0
            and float(x["cant_deficiency_mm"]) == 100.0]
    for x, w in zip(mine, sharp.wheelsets, strict=True):
        assert x["wheelset"] == w.name
        assert float(x["y_rel_mm"]) == pytest.approx(1e3 * w.y_rel, rel=1e-5, abs=1e-6)
        outer = next(q for q in w.wheels if q.outer)
        assert float(x["y_over_q_outer"]) == pytest.approx(outer.y_over_q, rel=1e-5,
                                                           abs=1e-9)
    # Nadal from the profile's flange angle and mu = 0.3, by hand
    gamma = setup.contact.flange_angle_rad[0]
    nadal = (math.tan(gamma) - 0.3) / (1.0 + 0.3 * math.tan(gamma))
    for x in rows:
        assert float(x["nadal_limit"]) == pytest.approx(nadal, rel=1e-5)
        assert (x["nadal_ok"] == "true") == (float(x["y_over_q_outer"]) <= nadal)
        assert (x["prudhomme_ok"] == "true") == (
            abs(float(x["sigma_y_kn"])) <= float(x["prudhomme_limit_kn"]))
        assert x["flange_contact"] in ("true", "false")


def test_sweep_flags_match_the_radius_of_first_flange_contact(run):
    r, out = run
    sw = r.results["curving-contact-sweep"]
    rows = _csv(out, "curving-contact-sweep")
    assert all(x["equilibrium"] == "true" for x in rows)
    # on this grid the flange is touched exactly below each cant deficiency's limit
    for hd, r_min in zip(sw.cant_deficiencies_m, sw.min_radius_m, strict=True):
        mine = [x for x in rows if float(x["cant_deficiency_mm"]) == pytest.approx(1e3 * hd)]
        assert mine
        for x in mine:
            assert (x["flange_contact"] == "true") == (float(x["radius_m"]) < r_min)
    # more cant deficiency pushes the consist outward: the flange is reached sooner
    assert sw.min_radius_m[1] > sw.min_radius_m[0]
    assert any(x["flange_contact"] == "true" for x in rows)


def test_limits_and_comparison_reach_the_page(run, setup):
    r, _ = run
    page = render_page(r, 1.0)
    assert "Beyond the report: curving on real wheels and rails" in page
    assert "Nadal" in page and "EN 14363" in page and "Prud" in page
    sw = r.results["curving-contact-sweep"]
    for hd, r_min in zip(sw.cant_deficiencies_m, sw.min_radius_m, strict=True):
        assert f"{1e3 * hd:.0f} mm: {r_min:.0f} m" in page
    # the articulated row of the comparison is the same consist on the same curve
    sharp = curve_contact(None, 600.0, setup=setup, cant_deficiency_m=0.1)
    row = re.search(r"<tr><td>articulated</td>(.*?)</tr>", page)
    assert row is not None
    cells = re.findall(r"<td>(.*?)</td>", row.group(1))
    assert float(cells[0]) == pytest.approx(1e3 * sharp.max_y, abs=0.006)
    assert float(cells[2]) == pytest.approx(sharp.max_y_over_q, abs=6e-4)
