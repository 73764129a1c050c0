"""Road sections (P Fig. 11) and profiles: flat, fade-in, cleat, file."""

import math

import numpy as np
import pytest

from tirerr_cli.config import ConfigError, validate
from tirerr_cli.road.profiles import build_profile, read_profile_csv
from tirerr_cli.road.sections import outer_diameter_m, road_sections


def cfg_of(**road):
    return validate({"road": road})


@pytest.mark.parametrize(
    "size, d_mm", [("235/60R18", 739.2), ("205/55R16", 631.9), ("315/80R22", 1062.8)]
)
def test_outer_diameter_from_size(size, d_mm):
    # D = rim (in) · 25.4 + 2 · W · AR / 100
    assert outer_diameter_m(size) * 1e3 == pytest.approx(d_mm, abs=1e-9)


@pytest.mark.parametrize("revs", [1, 3, 5])  # whole revolutions: a fraction is refused (test_frame_schema_ranges)
def test_calc_length_is_revolutions_of_the_circumference(revs):
    sec = road_sections(cfg_of(calc_revolutions=revs))
    assert sec.calc_length_m == pytest.approx(revs * math.pi * 0.7392, rel=1e-12)
    assert sec.calc_start_m == pytest.approx(sec.flat_length_m + sec.transition_length_m)


def test_auto_lengths_follow_the_documented_rules():
    cfg = validate({"vehicle": {"speed_kmh": 60}})
    sec = road_sections(cfg)
    # v times the ring-down 3 / (2 pi zeta f0) of a 25 Hz mode at zeta = 0.05 (PHYSICS §5.3)
    t_ring = 3 / (2 * math.pi * 0.05 * 25.0)
    assert sec.flat_length_m == pytest.approx(60 / 3.6 * t_ring, rel=2e-3)
    assert road_sections(validate({"vehicle": {"speed_kmh": 60}, "road": {"flat_time_s": 1.0}})).flat_length_m == pytest.approx(60 / 3.6)
    assert sec.transition_length_m == pytest.approx(2 * math.pi * 0.7392, rel=1e-12)
    assert sec.fade_in_length_m == pytest.approx(0.5 * sec.transition_length_m)
    # the flat length grows linearly with speed (P Fig. 13); the transition does not change
    sec30 = road_sections(validate({"vehicle": {"speed_kmh": 30}}))
    assert sec.flat_length_m == pytest.approx(2 * sec30.flat_length_m)
    assert sec.transition_length_m == sec30.transition_length_m


def test_explicit_lengths_are_kept():
    sec = road_sections(cfg_of(flat_length_m=3.0, transition_length_m=1.5, run_out_m=0.5))
    assert (sec.flat_length_m, sec.transition_length_m, sec.run_out_m) == (3.0, 1.5, 0.5)


def test_psd_profile_fades_in_over_the_transition():
    cfg = cfg_of(
        surface="rough_runway", flat_length_m=4.0, transition_length_m=4.0, calc_revolutions=6
    )
    sec = road_sections(cfg)
    p = build_profile(cfg, sec)
    x, z = p.x_m, p.z_m
    assert np.all(np.diff(x) > 0) and x[0] == 0.0 and x[-1] >= sec.total_length_m
    assert np.all(z[x <= sec.flat_length_m] == 0.0)  # flat length: exactly the datum
    # fade-in: the profile over the stationary road r is the raised cosine, 0 -> 1
    xi = x - sec.flat_length_m
    r = p.stationary.evaluate(xi)
    ramp = (xi > 0) & (xi < sec.fade_in_length_m)
    w = z[ramp] / r[ramp]
    assert np.all(np.diff(w[np.abs(r[ramp]) > 1e-3]) > 0)
    np.testing.assert_allclose(
        w, 0.5 * (1 - np.cos(np.pi * xi[ramp] / sec.fade_in_length_m)), atol=1e-8
    )
    # full amplitude from the end of the fade-in on, through the calculation section
    full = xi >= sec.fade_in_length_m
    np.testing.assert_allclose(z[full], r[full], rtol=0, atol=1e-10)
    calc = (x >= sec.calc_start_m) & (x < sec.calc_end_m)
    assert np.std(z[calc]) > 0.3 * np.sqrt(p.stationary.variance_m2())
    # small near the start of the transition, where w ≈ 0
    early = (xi > 0) & (xi < 0.05 * sec.fade_in_length_m)
    assert np.abs(z[early]).max() < 0.01 * np.abs(z[full]).max()


def test_same_unevenness_at_any_flat_length():
    # One spatial road serves every speed: the roughness is the same function r(x - flat),
    # whether the flat length falls on the sample grid or not.
    pa = build_profile(cfg_of(flat_length_m=2.0), road_sections(cfg_of(flat_length_m=2.0)))
    pb = build_profile(cfg_of(flat_length_m=7.3333), road_sections(cfg_of(flat_length_m=7.3333)))
    assert pa.stationary.n_samples == pb.stationary.n_samples
    assert pa.stationary.phase_rad.tobytes() == pb.stationary.phase_rad.tobytes()
    for p, flat in ((pa, 2.0), (pb, 7.3333)):
        sel = (p.x_m >= flat + 3.0) & (p.x_m < flat + 10.0)
        ref = pa.stationary.evaluate(p.x_m[sel] - flat)  # independent sum of cosines
        np.testing.assert_allclose(p.z_m[sel], ref, rtol=0, atol=1e-10 * np.abs(ref).max())


@pytest.mark.parametrize("w_mm, h_mm, r_mm", [(25, 10, 2), (25, 20, 5), (25, 25, 12.5), (40, 5, 5)])
def test_cleat_after_the_flat_length_with_its_size(w_mm, h_mm, r_mm):
    cfg = cfg_of(
        profile="cleat",
        flat_length_m=3.0,
        cleat={"width_mm": w_mm, "height_mm": h_mm, "corner_radius_mm": r_mm},
    )
    sec = road_sections(cfg)
    p = build_profile(cfg, sec)
    x, z = p.x_m, p.z_m
    assert np.all(np.diff(x) > 0)
    up = x[z > 0]
    assert up.min() >= 3.0 and up.max() <= 3.0 + w_mm * 1e-3  # on [flat, flat + width]
    assert z.max() == pytest.approx(h_mm * 1e-3, abs=1e-12)
    # width at any height below the corner rounding is the full width (vertical faces)
    if h_mm > r_mm:
        zq = 0.5 * (h_mm - r_mm) * 1e-3
        top = int(np.argmax(z))
        x_front = np.interp(zq, z[: top + 1], x[: top + 1])  # z rises monotonically to the top
        x_rear = np.interp(zq, z[::-1][: len(z) - top], x[::-1][: len(z) - top])
        assert x_front == pytest.approx(3.0, abs=1e-6)  # vertical face, up to the 1 µm draft
        assert x_rear - x_front == pytest.approx(w_mm * 1e-3, abs=2e-6)
    # top corners are circular arcs of radius r: distance to the corner centre is r
    cx, cz = 3.0 + 1e-6 + r_mm * 1e-3, (h_mm - r_mm) * 1e-3
    arc = (x < cx) & (z > cz + 1e-9)
    np.testing.assert_allclose(np.hypot(x[arc] - cx, z[arc] - cz), r_mm * 1e-3, rtol=1e-9)
    assert np.all(z[(x < 3.0) | (x > 3.0 + w_mm * 1e-3)] == 0.0)


def test_flat_profile_is_zero():
    cfg = cfg_of(profile="flat")
    p = build_profile(cfg, road_sections(cfg))
    assert p.z_m.shape == p.x_m.shape and not np.any(p.z_m)


def test_file_profile_is_placed_after_the_flat_length_and_resampled(tmp_path):
    f = tmp_path / "p.csv"
    xs = np.arange(0.0, 20.0, 0.02)
    zs = 0.01 * np.sin(2 * np.pi * xs / 3.0)
    f.write_text(
        "# a measured road\nx_m,z_m\n"
        + "\n".join(f"{a + 100.0:.6f},{b:.9f}" for a, b in zip(xs, zs))
        + "\n"
    )
    cfg = cfg_of(profile="file", file=str(f), flat_length_m=2.0, transition_length_m=2.0)
    sec = road_sections(cfg)
    p = build_profile(cfg, sec)
    assert np.allclose(np.diff(p.x_m), 0.005)
    assert np.all(p.z_m[p.x_m <= 2.0] == 0.0)
    full = p.x_m >= 2.0 + sec.fade_in_length_m
    ref = np.interp(p.x_m[full] - 2.0, xs, zs)
    np.testing.assert_allclose(p.z_m[full], ref, atol=1e-9)  # the CSV holds 9 decimals


def test_file_too_short_names_the_file(tmp_path):
    f = tmp_path / "short.csv"
    f.write_text("x_m,z_m\n0,0\n1,0.001\n")
    cfg = cfg_of(profile="file", file=str(f))
    with pytest.raises(ConfigError, match="road.file .*short.csv.*needs"):
        build_profile(cfg, road_sections(cfg))


@pytest.mark.parametrize(
    "text, line, what",
    [
        ("x,z\n0,0\n", 1, "header"),
        ("# c\nx_m,z_m\n0,0\n1,abc\n", 4, "not a number"),
        ("x_m,z_m\n0,0\n1,0\n1,0\n", 4, "strictly increasing"),
        ("x_m,z_m\n0,0\n# gap\n\n2,0\n1.5,0\n", 6, "strictly increasing"),
        ("x_m,z_m\n0,0\n1,nan\n", 3, "finite"),
        ("x_m,z_m\n0,0\n1,2,3\n", 3, "two values"),
    ],
)
def test_bad_csv_names_file_and_line(tmp_path, text, line, what):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ConfigError) as ei:
        read_profile_csv(f)
    msg = str(ei.value)
    assert f"bad.csv:{line}:" in msg and what in msg and "road.file" in msg
