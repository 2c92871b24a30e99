"""A wheel–rail pair in one string (articss.contact.spec)."""

import pytest

from articss.contact import ContactSpec, ContactTable, parse_contact


def test_names_and_table():
    s = parse_contact("S1002/60E1/40")
    assert s == ContactSpec("S1002", "60E1", 40) and s.name == "S1002/60E1/40"
    t = s.table(y_max_mm=8.0)
    assert isinstance(t, ContactTable) and t is s.table(y_max_mm=8.0)   # cached
    assert parse_contact(s) is s
    assert parse_contact("S1002,UIC60,20").inclination == 20


def test_profile_files(tmp_path):
    import numpy as np

    from articss.contact import standard_profile

    w = standard_profile("S1002")
    path = tmp_path / "new.txt"
    path.write_text("\n".join(f"{y:.4f},{z:.4f}" for y, z in zip(w.y_mm, w.z_mm, strict=True)))
    s = parse_contact(f"{path},60E1,40")
    assert s.wheel == str(path) and "," in s.name
    table = s.table(y_max_mm=6.0)
    ref = parse_contact("S1002/60E1/40").table(y_max_mm=6.0)
    # the file holds 1e-4 mm coordinates and read_profile interpolates them afresh: 0.025 mm of
    # Delta r (0.6 %) near the flange root, far below a measured profile's noise
    assert np.allclose(table.delta_r_mm, ref.delta_r_mm, atol=0.03)


@pytest.mark.parametrize("spec, match", [
    ("S1002/60E1", "three fields"),
    ("S1002/60E1/40/2", "three fields"),
    ("S1002/60E1/forty", "an integer"),
    ("S1002/60E1/5", "outside 1:10"),
    ("S1003/60E1/40", "neither a standard profile"),
    ("60E1/S1002/40", "is a rail profile, given as the wheel"),
    ("S1002/60E2/40", "60E2: no public source"),
    ("", "wheel/rail/inclination"),
])
def test_bad_specs_one_line(spec, match):
    with pytest.raises(ValueError, match=match) as err:
        parse_contact(spec)
    assert "\n" not in str(err.value)


def test_bad_track_values():
    with pytest.raises(ValueError, match="gauge_mm must be within"):
        parse_contact("S1002/60E1/40", gauge_mm=1.435)
