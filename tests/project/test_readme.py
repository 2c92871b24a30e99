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
