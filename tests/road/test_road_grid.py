"""Road height grids (tirerr_cli.road.grid): OpenCRG files through pycrg, the long-format
grid CSV, and the strip under the tyre.

References: the sample file's own generator (scripts/make_sample_crg.py), files written by
pycrg.write, and surfaces linear in u and v, whose interpolation is exact in binary
arithmetic when every coordinate and coefficient is dyadic.
"""

import logging
import sys
from pathlib import Path

import numpy as np
import pytest

from tirerr_cli.config import ConfigError
from tirerr_cli.road.grid import (
    RoadGrid,
    read_crg,
    read_grid_csv,
    resample_along,
    track_strip,
    write_grid_csv,
)


@pytest.fixture
def pycrg():
    """pycrg (the optional extra crg): the tests that read or write OpenCRG files skip
    without it; the grid-CSV, strip and isotropic tests run regardless."""
    return pytest.importorskip("pycrg")


ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "tirerr_cli" / "data" / "roads" / "sample_track.crg"


def _f32(a):
    return np.asarray(a, dtype=np.float64).astype(np.float32).astype(np.float64)


def _random_grid(nu=23, nv=7, du=0.01, v0=-0.03, dv=0.01, seed=3):
    u = du * np.arange(nu)
    v = v0 + dv * np.arange(nv)
    z = np.random.default_rng(seed).normal(scale=2e-3, size=(nu, nv))
    return u, v, z


# --- 1. the shipped sample ---------------------------------------------------------------


def test_sample_file_is_the_generator_surface_in_float32(tirerr_log, pycrg, load_script):
    g = read_crg(SAMPLE)
    assert g.z_m.shape == (1401, 41) and g.z_m.dtype == np.float64
    assert g.u_m[0] == 0.0 and g.u_m[-1] == pytest.approx(14.0, abs=1e-12)
    assert g.du_m == pytest.approx(0.01, rel=1e-12) and g.dv_m == pytest.approx(0.01, rel=1e-12)
    assert g.v_m[0] == pytest.approx(-0.2, abs=1e-12) and g.v_m[-1] == pytest.approx(0.2, abs=1e-12)
    assert np.all(np.isfinite(g.z_m)) and np.all(g.z_m[0] == 0.0)
    assert 1e-3 < np.sqrt(np.mean(g.z_m**2)) < 1e-2  # a few mm RMS
    assert g.source == f"crg: {SAMPLE}"
    assert SAMPLE.stat().st_size < 300_000
    assert not [r for r in tirerr_log if r.levelno >= logging.WARNING]  # no slope/banking

    u, v, z = load_script("make_sample_crg").sample_surface()
    np.testing.assert_array_equal(g.u_m, u)
    np.testing.assert_array_equal(g.v_m, v)
    # float32 rounding of z (half an ulp: <= 2^-24 |z|), whatever libm's last bit of cos does
    assert np.all(np.abs(g.z_m - z) <= 2.0**-24 * np.abs(z) + 1e-30)
    assert np.mean(g.z_m == _f32(z)) > 0.999


# --- 2. CRG and CSV agree bit for bit --------------------------------------------------------


@pytest.mark.parametrize("fmt", ["KRBI", "KDBI", "LDFI"])
def test_crg_and_csv_give_bit_identical_grids(tmp_path, fmt, pycrg):
    u, v, z = _random_grid(nu=41, nv=9, du=0.013, v0=-0.33, dv=0.07)
    z32 = _f32(z)
    crg, csv = tmp_path / "g.crg", tmp_path / "g.csv"
    pycrg.write(crg, z32 if fmt == "LDFI" else z, 0.013, v, fmt=fmt)
    write_grid_csv(csv, RoadGrid(u, v, z32, "test"))
    a, b = read_crg(crg), read_grid_csv(csv)
    for name in ("u_m", "v_m", "z_m"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype == np.float64 and x.shape == y.shape
        assert x.tobytes() == y.tobytes(), name
    assert a.source == f"crg: {crg}" and b.source == f"csv: {csv}"


def test_csv_round_trip_is_exact_in_any_row_order(tmp_path):
    u, v, z = _random_grid()
    g = RoadGrid(u, v, z * np.pi, "test")
    p = tmp_path / "g.csv"
    write_grid_csv(p, g)
    back = read_grid_csv(p)
    assert back.z_m.tobytes() == g.z_m.tobytes() and back.u_m.tobytes() == g.u_m.tobytes()
    lines = p.read_text().splitlines()
    body = lines[2:]
    np.random.default_rng(0).shuffle(body)
    q = tmp_path / "shuffled.csv"
    q.write_text("\n".join(["# shuffled", "", lines[1], *body, "# end", ""]))
    assert read_grid_csv(q).z_m.tobytes() == g.z_m.tobytes()


def test_crg_modifiers_apply_but_slope_and_banking_do_not(tmp_path, tirerr_log, pycrg):
    u, v, z = _random_grid()
    p = tmp_path / "sb.crg"
    pycrg.write(p, z, 0.01, v, slope=0.02, banking=np.linspace(0.0, 0.03, u.size))
    g = read_crg(p)
    np.testing.assert_array_equal(g.z_m, _f32(z))  # the grid alone: no ref_z, no bank * v
    warned = [r.getMessage() for r in tirerr_log if r.levelno == logging.WARNING]
    assert (
        len(warned) == 1
        and "slope of up to 2 %" in warned[0]
        and "banking of up to 3 %" in warned[0]
    )
    assert str(p) in warned[0]

    q = tmp_path / "scaled.crg"
    pycrg.write(q, z, 0.01, v, u0=2.5, mods={"scale_z_grid": 2.0})
    g = read_crg(q)
    np.testing.assert_array_equal(g.z_m, 2.0 * _f32(z))
    assert g.u_m[0] == 2.5


def test_straight_line_at_any_heading_is_accepted(tmp_path, pycrg):
    u, v, z = _random_grid()
    p = tmp_path / "rot.crg"
    pycrg.write(p, z, 0.01, v, phi=0.7, mods={})  # no modifiers: the heading stays 0.7
    np.testing.assert_array_equal(read_crg(p).z_m, _f32(z))
    q = tmp_path / "wiggle.crg"
    pycrg.write(q, z, 0.01, v, phi=np.linspace(0.0, 5e-4, u.size - 1))  # within the tolerance
    np.testing.assert_array_equal(read_crg(q).z_m, _f32(z))


def test_pycrg_messages_stay_off_stderr(tmp_path, capfd, pycrg):
    u, v, z = _random_grid()
    p = tmp_path / "ok.crg"
    pycrg.write(p, z, 0.01, v)
    bad = tmp_path / "bad.crg"
    bad.write_bytes(b"\x00\xff garbage \x80\n" * 100)
    read_crg(p)
    with pytest.raises(ConfigError):
        read_crg(bad)
    assert capfd.readouterr().err == ""


# --- 3. bad input ------------------------------------------------------------------------------


def _raises(fn, *parts):
    with pytest.raises(ConfigError) as ei:
        fn()
    msg = str(ei.value)
    assert "\n" not in msg
    for part in parts:
        assert part in msg, (part, msg)
    return msg


def test_crg_garbage_truncated_and_missing_files(tmp_path, pycrg):
    garbage = tmp_path / "garbage.crg"
    garbage.write_bytes(np.random.default_rng(0).bytes(4000))
    msg = _raises(
        lambda: read_crg(garbage), f"road.file {garbage}: pycrg cannot read it as an OpenCRG file ("
    )
    assert msg.isprintable() and len(msg) < 400
    assert "no data section" in msg

    u, v, z = _random_grid(nu=200)
    good = tmp_path / "good.crg"
    pycrg.write(good, z, 0.01, v)
    data = good.read_bytes()
    cut = tmp_path / "cut.crg"
    cut.write_bytes(data[: len(data) // 2])
    _raises(
        lambda: read_crg(cut),
        f"road.file {cut}: pycrg cannot read it",
        "not contain enough records",
    )

    missing = tmp_path / "nope.crg"
    _raises(
        lambda: read_crg(missing), f"road.file {missing}: pycrg cannot read it", "(file not found)"
    )
    _raises(lambda: read_crg(tmp_path), "pycrg cannot read it", "directory")


def test_crg_without_pycrg(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "pycrg", None)  # `import pycrg` raises ImportError
    _raises(
        lambda: read_crg(SAMPLE),
        "road.profile: crg needs the optional package pycrg: pip install 'tirerr[crg]'",
        "pip install pycrg",
    )


def _opencrg_keep_last(z):
    """OpenCRG's grid_nan_mode 2 (crgLoaderHandleNaNs, c-api/baselib/src/crgLoader.c) written
    out independently: per cross section, each NaN takes the height of its neighbour at lower
    v, and NaN at the lowest v (before any height) the first height above them."""
    z = np.array(z, dtype=float)
    for row in z:
        for j in range(1, row.size):
            if np.isnan(row[j]):
                row[j] = row[j - 1]
        for j in range(row.size - 1, 0, -1):
            if np.isnan(row[j - 1]) and not np.isnan(row[j]):
                row[j - 1] = row[j]
    return z


def test_crg_nan_is_kept_as_nan_or_filled_by_an_opencrg_mode(tmp_path, pycrg):
    # pycrg.write allows NaN only at the left and right borders of a cross section (roads of
    # varying width); OpenCRG's default modifiers would fill them with the last valid value
    u, v, z = _random_grid()
    z[5, 0] = z[7, -1] = z[7, -2] = np.nan
    p = tmp_path / "nan.crg"
    pycrg.write(p, z, 0.01, v)
    with pycrg.DataSet.open(p) as ds:  # the default reading fills them ...
        assert np.isfinite(ds.grid().z).all()
    g = read_crg(p)  # ... tirerr keeps them: the road decides where a height is needed
    assert np.array_equal(np.isnan(g.z_m), np.isnan(z))
    np.testing.assert_array_equal(g.z_m[~np.isnan(z)], _f32(z)[~np.isnan(z)])
    last = read_crg(p, "keep_last").z_m
    np.testing.assert_array_equal(last, _opencrg_keep_last(_f32(z)))
    assert last[7, -1] == last[7, -3] and last[5, 0] == last[5, 1]  # the fill is not a no-op
    zero = read_crg(p, "set_zero").z_m
    np.testing.assert_array_equal(zero, np.where(np.isnan(z), 0.0, _f32(z)))
    with pytest.raises(ValueError, match="nan_mode"):
        read_crg(p, "refuse")  # the road's default, not an OpenCRG mode


def test_crg_curved_reference_line_is_read_on_its_grid_with_one_warning(tmp_path, tirerr_log, pycrg):
    u, v, z = _random_grid()
    p = tmp_path / "curved.crg"
    pycrg.write(p, z, 0.01, v, phi=np.linspace(0.0, 0.05, u.size - 1))
    g = read_crg(p)
    np.testing.assert_array_equal(g.z_m, _f32(z))  # the (u, v) grid as stored
    np.testing.assert_array_equal(g.u_m, u)
    warned = [r.getMessage() for r in tirerr_log if r.levelno == logging.WARNING]
    assert len(warned) == 1, warned
    for part in (f"road.file {p}: the reference line is curved", "heading changes by 0.05 rad",
                 "(u, v) grid", "its curvature is not"):
        assert part in warned[0], (part, warned[0])


def test_crg_non_uniform_v_and_units_are_refused(tmp_path, pycrg):
    u, v, z = _random_grid(nv=3)
    p = tmp_path / "nonuniform.crg"
    pycrg.write(p, z, 0.01, [-0.1, 0.0, 0.25])
    _raises(lambda: read_crg(p), f"road.file {p}: its long sections are not uniformly spaced")

    q = tmp_path / "ok.crg"
    pycrg.write(q, z, 0.01, v)
    head, sep, data = q.read_bytes().partition(b"\n$$$$")
    mm = tmp_path / "mm.crg"
    mm.write_bytes(head.replace(b"D:long section 2,m\n", b"D:long section 2,mm\n") + sep + data)
    _raises(
        lambda: read_crg(mm), f"road.file {mm}: channel 'long section 2' is in 'mm'", "in m only"
    )


def _csv(tmp_path, text, name="g.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD_ROWS = [
    "0.0,0.0,1.0",
    "0.0,0.5,2.0",
    "0.5,0.0,3.0",
    "0.5,0.5,4.0",
    "1.0,0.0,5.0",
    "1.0,0.5,6.0",
]


def test_csv_bad_input(tmp_path):
    ok = _csv(tmp_path, "\n".join(["# comment", "x_m,y_m,z_m", *GOOD_ROWS]) + "\n", "ok.csv")
    g = read_grid_csv(ok)
    np.testing.assert_array_equal(g.z_m, [[1, 2], [3, 4], [5, 6]])

    p = _csv(tmp_path, "\n".join(["x_m,y_m,z_m", *GOOD_ROWS[:3], *GOOD_ROWS[4:]]), "missing.csv")
    _raises(
        lambda: read_grid_csv(p),
        f"road.file {p}: the points do not form a full grid",
        "1 of the 3 × 2 = 6",
        "the first x = 0.5, y = 0.5 m",
    )
    p = _csv(tmp_path, "\n".join(["# c", "x_m,y_m,height_m", *GOOD_ROWS]), "header.csv")
    _raises(lambda: read_grid_csv(p), f"road.file {p}:2: header must be 'x_m,y_m,z_m'")
    p = _csv(
        tmp_path, "\n".join(["x_m,y_m,z_m", *GOOD_ROWS[:4], "1.0,0.0,abc", GOOD_ROWS[5]]), "nan.csv"
    )
    _raises(lambda: read_grid_csv(p), f"road.file {p}:6: not a number in '1.0,0.0,abc'")
    p = _csv(tmp_path, "\n".join(["x_m,y_m,z_m", *GOOD_ROWS, GOOD_ROWS[2]]), "dup.csv")
    _raises(
        lambda: read_grid_csv(p),
        f"road.file {p}:8: the point x = 0.5, y = 0.0 m is given twice",
        "line 4",
    )
    p = _csv(
        tmp_path,
        "\n".join(["x_m,y_m,z_m", *GOOD_ROWS[:4], "1.5,0.0,5.0", "1.5,0.5,6.0"]),
        "step.csv",
    )
    _raises(
        lambda: read_grid_csv(p), f"road.file {p}:6: x_m = 1.5 is 1 m after 0.5", "uniformly spaced"
    )
    p = _csv(tmp_path, "\n".join(["x_m,y_m,z_m", "0,0,1", "1,0,2"]), "narrow.csv")
    _raises(lambda: read_grid_csv(p), f"road.file {p}:", "1 distinct y", "at least 2 of each")
    p = _csv(tmp_path, "x_m,y_m,z_m\n0,0,1,2\n", "fields.csv")
    _raises(lambda: read_grid_csv(p), f"road.file {p}:2: expected three values")
    p = _csv(tmp_path, "x_m,y_m,z_m\n0,0,inf\n", "inf.csv")
    _raises(lambda: read_grid_csv(p), f"road.file {p}:2: values must be finite")
    p = _csv(tmp_path, "# only a comment\n", "empty.csv")
    _raises(lambda: read_grid_csv(p), f"road.file {p}: no header line 'x_m,y_m,z_m'")
    p = tmp_path / "absent.csv"
    _raises(lambda: read_grid_csv(p), f"road.file {p}: file not found")


def test_track_strip_on_a_grid_narrower_than_the_tyre():
    u, v, z = _random_grid(nv=9, v0=-0.04, dv=0.01)  # v = -0.04..0.04
    g = RoadGrid(u, v, z, "test")
    _raises(
        lambda: track_strip(g, 0.01, 0.05, "road.file x.crg"),
        "road.file x.crg: the grid spans v = -0.04..0.04 m",
        "road.crg.lateral_offset_m = 0.01 needs v = -0.04..0.06 m",
        "width 0.1 m",
    )


# --- 4. strip and resampling on a linear surface -------------------------------------------------

A, B = 0.0625, -0.375  # dyadic: z = A u + B v is exact in binary floating point


def _linear():
    u = 0.25 + 0.125 * np.arange(17)  # starts at 0.25: xi counts from the first u
    v = -0.5 + 0.0625 * np.arange(17)
    return RoadGrid(u, v, A * u[:, None] + B * v[None, :], "linear")


def test_track_strip_keeps_the_covering_columns_plus_one():
    g = _linear()
    s = track_strip(g, 0.125, 0.1, "w")  # y = v - 0.125; cover -0.1..0.1 -> y -0.125..0.125
    np.testing.assert_array_equal(s.v_m, 0.0625 * np.arange(-3, 4))  # plus one each side
    np.testing.assert_array_equal(s.z_m, A * g.u_m[:, None] + B * (s.v_m[None, :] + 0.125))
    np.testing.assert_array_equal(s.u_m, g.u_m)
    # edges on grid lines: those lines cover them
    s = track_strip(g, 0.0, 0.125, "w")
    np.testing.assert_array_equal(s.v_m, 0.0625 * np.arange(-3, 4))
    # at the grid's own border: no column beyond to add
    s = track_strip(g, 0.25, 0.25, "w")
    np.testing.assert_array_equal(s.v_m, 0.0625 * np.arange(-5, 5))
    assert s.v_m[-1] + 0.25 == g.v_m[-1]


def test_resample_along_is_linear_in_u_and_clamps():
    g = _linear()
    xi = np.array([0.0, 0.03125, 0.125, 0.1875, 1.0, 1.984375, 2.0])
    out = resample_along(g, xi)
    assert out.shape == (xi.size, g.v_m.size)
    np.testing.assert_array_equal(out, A * (g.u_m[0] + xi)[:, None] + B * g.v_m[None, :])
    ends = resample_along(g, [-1.0, 2.0, 3.5])
    np.testing.assert_array_equal(ends, g.z_m[[0, -1, -1]])
    # a non-linear grid: every column as np.interp would give it
    u, v, z = _random_grid()
    r = RoadGrid(u, v, z, "r")
    xi = np.linspace(0.0, u[-1] - u[0], 57)
    ref = np.column_stack([np.interp(u[0] + xi, u, z[:, j]) for j in range(v.size)])
    np.testing.assert_allclose(resample_along(r, xi), ref, rtol=0, atol=1e-15)
