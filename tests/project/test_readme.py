"""The README's API tour runs as written (it is the first code a user copies)."""

import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_readme_tour_runs(capsys):
    text = README.read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README has no python block"
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)  # noqa: S102
    res = namespace["res"]
    # the numbers quoted in the README's comment
    assert f"{res.speed_kmh:.1f}" == "320.9" and f"{res.frequency_hz:.3f}" == "1.557"
    assert res.largest_element == "truck10.y"
    assert namespace["lat"].n_dof == 98 and namespace["vert"].n_dof == 33
    assert namespace["lat3"].consist.trucks[0].values["conicity"] == 0.05


def test_readme_quick_start_commands_exist():
    text = README.read_text()
    assert "articss report --quick" in text and "python -m pytest -q" in text


def test_readme_long_consist_number():
    import articss

    text = README.read_text()
    assert "gives 311.45 km/h" in text
    r = articss.critical_speed(articss.lateral_model(articss.articulated(200)))
    assert r.method == "track" and f"{r.speed_kmh:.2f}" == "311.45"
    assert f"{articss.long_train_limit().speed_kmh:.2f}" == "311.44"


def _readme_commands() -> dict:
    """The README's command list: ``{command: text}``, continuation lines joined."""
    text = README.read_text()
    block = text[text.index("## Command line"):]
    block = re.search(r"```text\n(.*?)```", block, flags=re.S).group(1)
    out: dict = {}
    for line in block.splitlines():
        m = re.match(r"articss (\S+)\s+(.*)", line)
        if m:
            name = m.group(1)
            out[name] = m.group(2)
        elif line.strip():
            out[name] += " " + line.strip()
    return out


def _options(text: str) -> dict:
    """``{option: (optional, choices)}`` of one command's README text: optional when it
    stands in brackets or in a parenthesised alternative; choices when written ``A|B``."""
    found = {}
    for m in re.finditer(r"--[a-z][a-z0-9-]*", text):
        before = text[:m.start()]
        optional = (before.count("[") > before.count("]")
                    or before.count("(") > before.count(")"))
        after = re.match(r" ([\w.-]+(?:\|[\w.-]+)+)", text[m.end():])
        found[m.group()] = (optional, tuple(after.group(1).split("|")) if after else None)
    return found


def test_readme_command_list_matches_the_parser():
    """Every command and every option of the parser is in the README's list, optional
    options in brackets, required ones not, and the choices written as the parser's."""
    import argparse

    from articss.cli import build_parser

    readme = _readme_commands()
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert set(readme) == set(sub.choices), "commands of the README's list != the parser's"
    for name, sp in sub.choices.items():
        got = _options(readme[name])
        want = {a.option_strings[-1]: a for a in sp._actions
                if a.option_strings and not isinstance(a, argparse._HelpAction)}
        assert set(got) == set(want), f"articss {name}: README options differ from the parser"
        for opt, action in want.items():
            optional, choices = got[opt]
            assert optional is not action.required, f"articss {name} {opt}: brackets"
            if choices is not None and action.choices is None:
                # an alternation without choices is the metavar (NAME|FILE)
                assert "|".join(choices) == action.metavar, f"articss {name} {opt}: metavar"
            elif choices is not None:
                assert set(choices) == set(action.choices), f"articss {name} {opt}: choices"
        for action in sp._actions:
            if not action.option_strings:  # a positional: named, outside brackets
                word = action.metavar or action.dest.upper()
                assert word in readme[name].split()[0], f"articss {name}: {word} missing"
