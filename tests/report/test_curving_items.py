"""The curving items of the report: their numbers are the curving module's, and flange
contact survives into the page (a linear result beyond its validity is never shown bare)."""

from __future__ import annotations

import pytest

import articss
from articss.curving.studies import TRADEOFF_CURVE
from articss.parameters import load_parameters
from articss.report.curving_items import CURVING_SECTION, add_curving_items
from articss.report.page import render_page
from articss.report.runner import Report


def _run(tmp_path, params):
    r = Report(tmp_path, params, 10, True, 1, None)
    add_curving_items(r)
    r.run()
    assert [it.error for it in r.items] == [None, None, None]
    assert {it.section for it in r.items} == {CURVING_SECTION}
    return r


def test_curving_items_report_the_curving_module_numbers(tmp_path):
    r = _run(tmp_path, None)
    res = r.results["beyond-curving"]
    ref = articss.curve(articss.lateral_model(articss.articulated(3)),
                        TRADEOFF_CURVE["radius_m"],
                        cant_deficiency_m=TRADEOFF_CURVE["cant_deficiency_m"])
    assert r.headline["beyond_curving_attack_mrad"].value == pytest.approx(1e3 * ref.max_attack)
    assert res.max_attack == pytest.approx(ref.max_attack)
    lim = articss.min_radius_no_flange(articss.lateral_model(articss.articulated(3)),
                                       cant_deficiency_m=TRADEOFF_CURVE["cant_deficiency_m"])
    assert r.headline["beyond_min_radius_m"].value == pytest.approx(lim.radius_m)
    for name in ("beyond-curving", "beyond-curving-sweep", "beyond-curving-tradeoff"):
        assert (tmp_path / f"{name}.svg").stat().st_size > 1000
    rows = (tmp_path / "beyond-curving-tradeoff.csv").read_text().splitlines()
    assert len(rows) == 1 + 4 and rows[0].startswith("k_px_n_per_m,")
    page = render_page(r, 1.0)
    assert "FLANGE CONTACT" not in page and "the linear result holds" in page


def test_flange_contact_survives_into_the_page(tmp_path):
    # a 2 mm clearance is reached by the 5-6 mm offsets of the stated curve
    r = _run(tmp_path, load_parameters(flange_clearance=0.002))
    assert not r.results["beyond-curving"].linear_valid
    page = render_page(r, 1.0)
    assert "FLANGE CONTACT" in page and "invalid" in page
