"""``articss report``: the quick report is complete and its headline numbers match the API."""

import json
import re

import pytest

import articss
import articss.report as report
from articss.cli import main

LATERAL_FIGURES = (["fig-2-10", "fig-2-11", "fig-2-12", "fig-2-20", "fig-2-21"]
                   + [f"fig-2-{k}" for k in range(13, 20)]
                   + [f"fig-2-{k}" for k in range(22, 26)]
                   + ["masses", "cars-5-10", "mixed", "locus", "sensitivity"])
LATERAL_TABLES = ["critical", "table-2-3", "yaw-removed"]
VERTICAL_FIGURES = ([f"fig-3-{k}" for k in range(3, 26)] + ["discrete"])
VERTICAL_TABLES = ["table-3-3", "table-3-4"]


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    rc = main(["report", "--quick", "--strict", "--out", str(out)])
    html = (out / "index.html").read_text(encoding="utf-8")
    return rc, out, html


def _headline(html):
    rows = re.findall(r'<tr data-key="([^"]+)" data-value="([^"]*)">', html)
    return dict(rows)


def test_exit_status_and_no_error_box(quick_report):
    rc, out, html = quick_report
    assert rc == 0
    assert 'class="error"' not in html


@pytest.mark.parametrize("item", LATERAL_FIGURES + VERTICAL_FIGURES)
def test_every_figure_written_and_linked(quick_report, item):
    _, out, html = quick_report
    assert (out / f"{item}.svg").stat().st_size > 1000
    assert f'id="{item}"' in html
    assert f'src="{item}.svg"' in html


@pytest.mark.parametrize("item", LATERAL_TABLES + VERTICAL_TABLES)
def test_every_table_written(quick_report, item):
    _, out, html = quick_report
    lines = (out / f"{item}.csv").read_text().splitlines()
    assert len(lines) >= 2
    assert f'id="{item}"' in html and f'href="{item}.csv"' in html


def test_headline_equals_api(quick_report, baseline_critical):
    _, out, html = quick_report
    head = _headline(html)
    assert float(head["critical_speed_kmh"]) == pytest.approx(baseline_critical.speed_kmh,
                                                              rel=1e-12)
    assert float(head["critical_frequency_hz"]) == pytest.approx(baseline_critical.frequency_hz,
                                                                 rel=1e-12)
    assert head["critical_largest_element"] == baseline_critical.largest_element
    js = json.loads((out / "headline.json").read_text())
    assert js["headline"]["critical_speed_kmh"] == pytest.approx(baseline_critical.speed_kmh)
    assert js["errors"] == []


def test_table_2_3_equals_api(quick_report):
    _, _, html = quick_report
    head = _headline(html)
    p = articss.load_parameters(conicity=0.015)
    # The report's studies search 50-500 km/h in quick mode; bisection tolerance 0.01 km/h.
    v = articss.critical_speed(articss.articulated(10, params=p), 50, 500).speed_kmh
    assert float(head["conicity_0.015_kmh"]) == pytest.approx(v, abs=0.02)


def test_report_values_beside(quick_report):
    _, _, html = quick_report
    # The summary carries the report's value beside articss's: 311 km/h and Table 2-3.
    row = re.search(r'<tr data-key="critical_speed_kmh".*?</tr>', html).group(0)
    assert "311.0" in row and "badge" in row
    assert "Lateral of 10th Articulation Joint" in html


def test_failed_item_shows_error_box(tmp_path, monkeypatch):
    """A failing vertical item gives an error box and exit 0; a lateral failure exit 1."""

    def lateral(r):
        r.add("lateral", "ok-item", "an item that works", lambda: "<p>fine</p>")

    def vertical(r):
        def boom():
            raise RuntimeError("vertical model exploded")
        r.add("vertical", "bad-item", "an item that fails", boom)

    monkeypatch.setattr(report, "add_lateral_items", lateral)
    monkeypatch.setattr(report, "add_vertical_items", vertical)
    res = report.write_report(tmp_path / "a", quick=True)
    html = res.index.read_text()
    assert 'class="error"' in html and "vertical model exploded" in html
    assert [e.item for e in res.errors] == ["bad-item"]
    assert res.lateral_ok and res.exit_code() == 0 and res.exit_code(strict=True) == 1
    assert main(["report", "--quick", "--out", str(tmp_path / "b")]) == 0
    assert main(["report", "--quick", "--strict", "--out", str(tmp_path / "c")]) == 1

    monkeypatch.setattr(report, "add_lateral_items",
                        lambda r: r.add("lateral", "bad", "lateral fails", lambda: 1 / 0))
    assert main(["report", "--quick", "--out", str(tmp_path / "d")]) == 1
    assert "ZeroDivisionError" in (tmp_path / "d" / "index.html").read_text()
