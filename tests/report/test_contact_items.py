"""The real-wheel-rail items of the report: their numbers are the contact module's and the
hunting study's, every flag reaches the page, and the section is its own."""

from __future__ import annotations

import csv

import pytest

import articss
from articss.contact import linearise, parse_contact
from articss.models.factory import ModelPoint
from articss.report.contact_items import CONTACT_SECTION, add_contact_items
from articss.report.page import render_page
from articss.report.runner import Report


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("contact-report")
    r = Report(out, None, 10, True, 1, None)
    add_contact_items(r)
    r.run()
    assert [it.error for it in r.items] == [None] * 5
    assert {it.section for it in r.items} == {CONTACT_SECTION}
    return r, out


def test_the_numbers_are_the_modules(run):
    r, out = run
    t = parse_contact("S1002/60E1/40").table()
    c3 = articss.contact.equivalent_conicity(t, [3.0]).tan_gamma_e[0]
    assert r.headline["beyond_contact_conicity_3mm"].value == pytest.approx(c3, rel=1e-12)
    direct = articss.critical_speed(ModelPoint(n_cars=3).with_contact(t).model())
    assert r.headline["beyond_contact_critical_kmh"].value == pytest.approx(direct.speed_kmh,
                                                                           abs=0.02)
    hunt = r.results["contact-hunting"]
    assert r.headline["beyond_hunting_lowest_kmh"].value == hunt.lowest_critical_speed_kmh
    lin = linearise(t, articss.articulated(3))
    rows = list(csv.DictReader(open(out / "beyond-contact-creep.csv", encoding="utf-8")))
    assert float(rows[0]["f11_n"]) == pytest.approx(lin.f11_n[0], rel=1e-12)
    assert float(rows[0]["w_app_n"]) == pytest.approx(lin.axle_load_n[0], rel=1e-12)
    crit = list(csv.DictReader(open(out / "beyond-contact-critical.csv", encoding="utf-8")))
    assert [row["case"] for row in crit][:3] == ["S1002/60E1/20", "S1002/60E1/30",
                                                  "S1002/60E1/40"]
    assert float(crit[2]["all_kmh"]) == pytest.approx(direct.speed_kmh, abs=0.02)
    for name in ("beyond-contact-geometry", "beyond-contact-conicity", "beyond-contact-hunting"):
        assert (out / f"{name}.svg").stat().st_size > 1000


def test_the_page_carries_the_flags_and_the_reading(run):
    r, _ = run
    page = render_page(r, 1.0)
    assert "Beyond the report: real wheels and rails" in page
    hunt = r.results["contact-hunting"]
    assert hunt.bifurcation in page and "near two-point contact" in page
    assert "flange contact (6.61 mm)" in page
    assert "57 of 57 amplitudes inside" in page          # EN 15302 E1 within its band
