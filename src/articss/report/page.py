"""HTML of the report page: value formatting, difference badges, tables, element names and
the page itself (run information, summary table, one section per item).
"""

from __future__ import annotations

import html
import math

import numpy as np

__all__ = ["CSS", "fmt_value", "badge", "describe_element", "html_table", "stability_note",
           "render_page", "source_name"]


def source_name(source: str) -> str:
    """How the page names a parameter set's source: the built-in baseline relative to the
    package (``articss/data/baseline.toml``), a user file as given, ``+overrides`` kept.

    Parameters
    ----------
    source : str
        :attr:`articss.Parameters.source`.

    Returns
    -------
    str
    """
    from pathlib import Path

    from ..parameters import baseline_path

    path, plus, rest = source.partition("+")
    try:
        builtin = Path(path).resolve() == baseline_path().resolve()
    except (OSError, ValueError):
        builtin = False
    name = "articss/data/baseline.toml (built-in baseline, report Table 2-2)" if builtin \
        else path
    return name + (f" + {rest}" if plus else "")

#: Inline style of the page.
CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.6em}h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:2em}
h3{margin-top:1.6em}table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f1f1f1}figure{margin:.8em 0 1.2em}
figure img{display:block;width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.9em;color:#444;margin-top:.3em}
.badge{padding:0 .4em;border-radius:.3em;font-size:.85em;white-space:nowrap}
td.value,td.num{white-space:nowrap}footer{margin-top:3em;border-top:2px solid #ccc}
.ok{background:#d7f2d7}.warn{background:#fbeec1}.bad{background:#f7cccc}
.error{border:2px solid #c00;background:#fff0f0;padding:.6em;margin:.6em 0}
.error pre{white-space:pre-wrap;font-size:.8em}.statement{font-style:italic;color:#444}
.files{font-size:.85em}.note{color:#8a5a00}code{background:#f5f5f5;padding:0 .2em}
.meta{font-size:.85em;color:#555}nav a{margin-right:.8em}
"""


def fmt_value(v, fmt=".4g") -> str:
    """A value as HTML table text: ``–`` for None, ``stable`` for NaN, escaped strings.

    Parameters
    ----------
    v : object
        Number, string or None.
    fmt : str
        Format specification of numbers (default ``".4g"``).

    Returns
    -------
    str
    """
    if v is None:
        return "–"
    if isinstance(v, str):
        return html.escape(v)
    if isinstance(v, (float, np.floating)) and not math.isfinite(v):
        return "stable" if math.isnan(v) else str(v)
    try:
        return format(v, fmt)
    except (TypeError, ValueError):
        return html.escape(str(v))


def badge(value, report) -> str:
    """A small coloured badge: the relative difference of two numbers.

    Green within 5 %, amber within 15 %, red above; empty for labels, None, non-finite
    values or a zero reference.

    Parameters
    ----------
    value : object
        articss's value.
    report : object
        The report's value.

    Returns
    -------
    str
        HTML ``<span>``, or ``""``.
    """
    if value is None or report is None:
        return ""
    if isinstance(value, str) or isinstance(report, str):
        return ""
    try:
        value, report = float(value), float(report)
    except (TypeError, ValueError):
        return ""
    if not (math.isfinite(value) and math.isfinite(report)) or report == 0:
        return ""
    d = (value - report) / abs(report)
    cls = "ok" if abs(d) <= 0.05 else ("warn" if abs(d) <= 0.15 else "bad")
    pct = round(d * 100, 1)
    text = "0.0 %" if pct == 0 else f"{pct:+.1f} %"  # never "-0.0 %"
    # U+2212 (minus sign) and a no-break space: the badge never wraps.
    text = text.replace("-", "\u2212").replace(" ", "\u00a0")
    return f'<span class="badge {cls}">{text}</span>'


def describe_element(label: str | None) -> str:
    """Plain-language name of a lateral coordinate label (``truck10.y`` -> ``lateral of truck
    10 frame``), as the report names its largest eigenvector elements.

    Parameters
    ----------
    label : str or None
        Coordinate label.

    Returns
    -------
    str
    """
    if not label:
        return "–"
    parts = label.split(".")
    what = {"y": "lateral", "yaw": "yaw", "roll": "roll", "z": "vertical", "pitch": "pitch"}
    if len(parts) == 3 and parts[1].startswith("ws"):
        side = "front" if parts[1] == "ws1" else "rear"
        return f"{side} wheelset {what.get(parts[2], parts[2])}, {_num(parts[0])}"
    if len(parts) == 2:
        body = _num(parts[0])
        if parts[0].startswith("truck"):
            body += " frame"
        return f"{what.get(parts[1], parts[1])} of {body}"
    return label


def _num(name: str) -> str:
    for stem in ("truck", "joint", "car", "conv"):
        if name.startswith(stem) and name[len(stem):].isdigit():
            return f"{stem} {name[len(stem):]}"
    return name


def stability_note(margin, what: str = "model") -> str:
    """HTML paragraph of a forced response's stability margin
    (:class:`articss.stability.StabilityMargin`): the least-damped mode at the speed, and its
    note (class ``note``) below the low-damping threshold.

    Parameters
    ----------
    margin : articss.stability.StabilityMargin
        The margin at the item's speed.
    what : str
        Which model (``"lateral model"``...).

    Returns
    -------
    str
    """
    at = "" if margin.speed is None else f" at {margin.speed_kmh:.4g} km/h"
    text = (f"Least-damped mode of the {html.escape(what)}{at}: "
            f"{margin.frequency_hz:.3g} Hz, ζ = {margin.damping_ratio:.3g} (largest at "
            f"<code>{html.escape(margin.largest_element)}</code>)")
    if not margin.note:
        return f"<p>{text}; above ζ = {margin.threshold:g}.</p>"
    return f"<p class='note'>{text}. {html.escape(margin.note)}.</p>"


def html_table(header, rows, cls="cmp") -> str:
    """An HTML table; header cells are escaped, body cells are HTML already.

    Parameters
    ----------
    header : sequence of str
        Column titles.
    rows : iterable of sequence of str
        Cells (HTML).
    cls : str
        CSS class of the table.

    Returns
    -------
    str
    """
    out = [f'<table class="{cls}"><tr>' + "".join(f"<th>{html.escape(h)}</th>"
                                                  for h in header) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>")
    return "\n".join(out) + "</table>"


def render_page(r, elapsed: float) -> str:
    """The ``index.html`` page of a run: run information, summary, every item.

    Parameters
    ----------
    r : articss.report.runner.Report
        The run, after :meth:`~articss.report.runner.Report.run`.
    elapsed : float
        Wall time, s.

    Returns
    -------
    str
        Self-contained HTML (inline style, no scripts, no external resources).
    """
    import control

    from .. import __version__

    rows = []
    for h in r.headline.values():
        val = h.value
        if val is None:
            attr = ""
        elif isinstance(val, (int, np.integer)):
            attr = str(int(val))
        elif isinstance(val, (float, np.floating)):
            attr = repr(float(val))  # full precision: the value the API returned
        else:
            attr = html.escape(str(val))
        shown = "failed / not computed" if val is None else fmt_value(val, h.fmt)
        if isinstance(val, str):
            shown = f"{html.escape(val)} ({describe_element(val)})"
        rows.append(f'<tr data-key="{h.key}" data-value="{attr}"><td>{html.escape(h.label)}'
                    f'</td><td class="value">{shown}</td><td>{fmt_value(h.report, h.fmt)}</td>'
                    f"<td>{html.escape(h.unit)}</td><td>{badge(val, h.report)}</td></tr>")
    head = ('<table id="headline" class="cmp"><tr><th>quantity</th><th>articss</th>'
            "<th>report</th><th>unit</th><th>difference</th></tr>" + "\n".join(rows)
            + "</table>")
    errors = [it for it in r.items if it.error]
    err_html = ""
    if errors:
        failed = f"{len(errors)} item{'s' if len(errors) != 1 else ''} failed:"
        items = "".join(f'<li><a href="#{it.id}">{html.escape(it.title)}</a> '
                        f"({it.section}): {html.escape(it.error)}</li>" for it in errors)
        err_html = f'<div class="error"><strong>{failed}</strong><ul>{items}</ul></div>'
    sections = []
    for sec, title in (("lateral", "Lateral stability (report chapter 2)"),
                       ("vertical", "Vertical response (report chapter 3)"),
                       ("beyond", "Beyond the report: lateral ride"),
                       ("curving-arrangement", "Beyond the report: curving and arrangement"),
                       ("contact", "Beyond the report: real wheels and rails"),
                       ("curving-contact", "Beyond the report: curving on real wheels and "
                                           "rails"),
                       ("nonlinear", "Beyond the report: linear designs on the nonlinear "
                                     "plant")):
        items = [it for it in r.items if it.section == sec]
        body = "".join(f'<section class="item" id="{it.id}"><h3>{html.escape(it.title)}</h3>'
                       f"{it.body}</section>\n" for it in items)
        sections.append(f'<h2 id="{sec}">{title}</h2>\n{body}')
    nav = " ".join(f'<a href="#{it.id}">{html.escape(it.id)}</a>' for it in r.items)
    mode = "quick (coarse grids)" if r.quick else "full"
    times = "".join(f"<tr><td><a href='#{it.id}'>{html.escape(it.title)}</a></td>"
                    f"<td class='num'>{it.seconds:.1f} s</td>"
                    f"<td>{'failed' if it.error else 'ok'}</td></tr>" for it in r.items)
    footer = (f'<footer><h2 id="run">Run information</h2><p class="meta">articss '
              f"{html.escape(__version__)}, python-control {html.escape(control.__version__)};"
              f" {mode}; wall time {elapsed:.0f} s; "
              f"{html.escape(getattr(r, 'batch_info', '') or '')}</p>"
              '<table class="cmp"><tr><th>item</th><th>time</th><th>status</th></tr>'
              f"{times}</table></footer>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>articss report: {r.n}-car articulated consist</title>
<style>{CSS}</style></head><body>
<h1>articss report: {r.n}-car articulated trainset</h1>
<p class="meta">{html.escape(r.consist().describe())}; parameters
<code>{html.escape(source_name(r.params.source))}</code>; {mode}.
Reference: <em>Modeling and Linear Analysis of High-Speed Articulated
Trainsets</em> (the report). Report values are mirrored from <code>docs/validation.md</code>;
badges give the relative difference (green ≤ 5 %, amber ≤ 15 %, red above).
Critical-speed studies search {r.vmin:g}-{r.vmax:g} km/h; "stable" means no instability in that
range.</p>
{err_html}
<h2 id="summary">Summary</h2>
{head}
<p class="meta">Machine-readable: <a href="headline.json">headline.json</a>.</p>
<nav>{nav}</nav>
{"".join(sections)}
{footer}
</body></html>
"""
