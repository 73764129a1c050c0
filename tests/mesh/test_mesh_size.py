"""Size designation parsing and nominal dimensions (PHYSICS §2)."""

import pytest

from tirerr_cli.mesh.size import measuring_rim_width_in, parse_size


def test_235_60r18_as_physics_states():
    s = parse_size("235/60R18")
    assert s.section_height_mm == pytest.approx(141.0)
    assert s.rim_diameter_mm == pytest.approx(457.2)
    assert s.outer_diameter_mm == pytest.approx(739.2)
    assert s.rim_width_in == 6.5  # 0.7 x 235 mm = 6.48 in -> 6.5


@pytest.mark.parametrize("text", ["205/55 R16", "205/55ZR16", " 205/55r16 "])
def test_spellings(text):
    s = parse_size(text)
    assert (s.section_width_mm, s.aspect_ratio_pct, s.rim_code_in) == (205, 55, 16)


def test_rim_width_rule_and_override():
    assert measuring_rim_width_in(205) == 5.5  # 143.5 mm = 5.65 in
    assert measuring_rim_width_in(265) == 7.5  # 185.5 mm = 7.30 in
    assert parse_size("235/60R18", 7.0).rim_width_in == 7.0


@pytest.mark.parametrize("bad", ["235/60", "R18", "235-60R18", "2355/60R18", ""])
def test_unparsable(bad):
    with pytest.raises(ValueError, match="not a tyre size designation"):
        parse_size(bad)
