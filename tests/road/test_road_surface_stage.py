"""gen-road with 3-D roads (issue 19): an OpenCRG file and the same grid as CSV give the same
road.h5; the 2-D profile stays the default; bad 3-D input exits 2 with one line."""

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.road.grid import RoadGrid, read_crg, write_grid_csv
from tirerr_cli.road.placement import fade_in


@pytest.fixture
def pycrg():
    """pycrg (the optional extra crg): the tests that read or write OpenCRG files skip
    without it; the grid-CSV, strip and isotropic tests run regardless."""
    return pytest.importorskip("pycrg")
runner = CliRunner()

# the quick-start road at a 10 mm spacing: 9.6 m after the flat length
ROAD = {"spacing_mm": 10.0, "transition_length_m": 1.0, "calc_revolutions": 1, "run_out_m": 0.3}


def _cfg(tmp_path, road, name="cfg.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump({"name": "r3d", "tyre": {"size": "235/60R18"}, "road": {**ROAD, **road}}))
    return p


def _gen(tmp_path, cfg, out):
    return runner.invoke(app, ["gen-road", str(cfg), "--out", str(tmp_path / out)])


def _grid(nu=501, nv=41):
    """A surface with structure in u and v (not separable), 5 m x 0.4 m at 10 mm."""
    u = 0.01 * np.arange(nu)
    v = -0.2 + 0.01 * np.arange(nv)
    z = (2e-3 * np.sin(2 * np.pi * u[:, None] / 1.3) * np.cos(2 * np.pi * v[None, :] / 0.7)
         + 1e-3 * np.sin(2 * np.pi * (u[:, None] + 2 * v[None, :]) / 0.45))
    return u, v, z


def _read(path):
    with h5py.File(path) as f:
        arrays = {k: f[k][()] for k in ("profile/x_m", "profile/z_m", "surface/x_m", "surface/y_m",
                                        "surface/z_m", "psd/estimate_m3")}
        # all but the source's name and the provenance (its inputs hash names the file)
        skip = ("profile", "surface", "file", "crg_lateral_offset_m", "inputs_sha256", "created_utc")
        attrs = {k: f.attrs[k] for k in f.attrs if k not in skip}
    return arrays, attrs


def test_a_crg_file_and_the_same_grid_as_csv_give_the_same_road(tmp_path, pycrg):
    u, v, z = _grid(nu=1201)
    crg = tmp_path / "road.crg"
    pycrg.write(crg, z, 0.01, v)
    g = read_crg(crg)  # OpenCRG holds the heights in float32: the CSV gets those values
    csv = tmp_path / "road.csv"
    write_grid_csv(csv, RoadGrid(g.u_m, g.v_m, g.z_m, "csv"))
    assert _gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(crg)}, "a.yaml"), "a").exit_code == 0
    assert _gen(tmp_path, _cfg(tmp_path, {"profile": "file", "file": str(csv)}, "b.yaml"), "b").exit_code == 0
    a, aa = _read(tmp_path / "a" / "road.h5")
    b, ba = _read(tmp_path / "b" / "road.h5")
    # the same grid; the CRG file's heights less their mean under the tyre (OpenCRG's reference
    # line carries an offset), the CSV's as they are (heights above the flat datum, as a profile
    # CSV's): the two roads differ by that datum, faded in as the roughness is
    for k in ("profile/x_m", "surface/x_m", "surface/y_m"):
        assert np.array_equal(a[k], b[k]), k
    with h5py.File(tmp_path / "a" / "road.h5") as f:
        w = fade_in(a["surface/x_m"] - f.attrs["flat_length_m"], f.attrs["fade_in_length_m"])
    d_surface = b["surface/z_m"] - a["surface/z_m"]
    d0 = float(np.median(d_surface[w == 1.0]))
    assert abs(d0) > 1e-5
    np.testing.assert_allclose(d_surface, np.broadcast_to(d0 * w[:, None], d_surface.shape), rtol=0, atol=1e-12)
    np.testing.assert_allclose(b["profile/z_m"] - a["profile/z_m"], d0 * w, rtol=0, atol=1e-12)
    assert aa.keys() == ba.keys()
    # the strip under the tyre (±0.55 W = ±129 mm, one column beyond): y = -0.14 .. 0.14 m
    y = a["surface/y_m"]
    assert y[0] == pytest.approx(-0.14) and y[-1] == pytest.approx(0.14)
    # the heights are the file's less their mean under the tyre (the datum: the strip's
    # columns, over the cross sections the road's 3.63 m after the flat length interpolates
    # between), shifted to the end of the flat length, zero on the flat
    with h5py.File(tmp_path / "a" / "road.h5") as f:
        flat, fade = f.attrs["flat_length_m"], f.attrs["fade_in_length_m"]
        rough = f.attrs["calc_start_m"] + f.attrs["calc_length_m"] + f.attrs["run_out_m"] - flat
        assert f.attrs["transverse"] == "measured"
    used_rows = g.u_m <= rough + 0.01 - 1e-9
    strip_cols = np.abs(v) <= 0.14 + 1e-9
    datum = np.mean(g.z_m[np.ix_(used_rows, strip_cols)])
    assert abs(datum) > 1e-5  # a datum the check below can see
    assert d0 == pytest.approx(datum, abs=1e-12)
    x = a["surface/x_m"]
    assert np.all(a["surface/z_m"][x < flat] == 0.0)
    after = np.flatnonzero(x > flat + fade + 0.05)[:20]
    j = int(np.argmin(np.abs(v - y[3])))
    ref = np.interp(x[after] - flat, g.u_m, g.z_m[:, j]) - datum
    assert np.allclose(a["surface/z_m"][after, 3], ref, atol=1e-12)
    # the profile is the centre track
    c = int(np.argmin(np.abs(y)))
    assert np.array_equal(a["profile/z_m"], a["surface/z_m"][:, c])


def test_the_coherent_road_has_no_surface_and_the_isotropic_one_has(tmp_path):
    assert _gen(tmp_path, _cfg(tmp_path, {"surface": "rough_runway"}, "a.yaml"), "a").exit_code == 0
    res = _gen(tmp_path, _cfg(tmp_path, {"surface": "rough_runway", "transverse": "isotropic"}, "b.yaml"), "b")
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "a" / "road.h5") as f:
        assert "surface" not in f and f.attrs["transverse"] == "coherent"
    with h5py.File(tmp_path / "b" / "road.h5") as f:
        y, zs, z = f["surface/y_m"][()], f["surface/z_m"][()], f["profile/z_m"][()]
        assert f.attrs["transverse"] == "isotropic"
        flat = f.attrs["flat_length_m"]
        x = f["profile/x_m"][()]
    assert y.size % 2 == 1 and y[y.size // 2] == 0.0 and y[-1] >= 0.6 * 0.235 - 1e-12
    assert np.array_equal(z, zs[:, y.size // 2])
    assert np.all(zs[x < flat] == 0.0)
    # across the tread the tracks differ (not the extruded road)
    rough = x > flat + 1.0
    assert np.std(zs[rough, 0] - zs[rough, -1]) > 0.1 * np.std(zs[rough, y.size // 2])


def test_bad_3d_input_exits_2_naming_the_file(tmp_path, pycrg, one_line_exit_2):
    junk = tmp_path / "junk.crg"
    junk.write_bytes(b"\x00\x01not a crg file\xff" * 50)
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(junk)}), "a"),
                     "junk.crg", "OpenCRG")
    u, v, z = _grid(nu=1201, nv=11)  # 0.1 m wide: narrower than the tyre
    narrow = tmp_path / "narrow.crg"
    pycrg.write(narrow, z, 0.01, -0.05 + 0.01 * np.arange(11))
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(narrow)}), "b"),
                     "narrow.crg", "road.crg.lateral_offset_m")
    u, v, z = _grid(nu=1201)
    z = z.copy()
    z[600, 20] = np.nan
    nan_csv = tmp_path / "nan.csv"
    nan_csv.write_text("x_m,y_m,z_m\n" + "".join(
        f"{a!r},{b!r},{c!r}\n" for i, a in enumerate(u.tolist()) for j, b in enumerate(v.tolist())
        for c in [float(z[i, j])]))
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "file", "file": str(nan_csv)}), "c"),
                     "nan.csv", "finite")
    short = tmp_path / "short.crg"
    u, v, z = _grid(nu=301)
    pycrg.write(short, z, 0.01, v)
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(short)}), "d"),
                     "short.crg", "long")
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "cleat", "transverse": "isotropic"}), "e"),
                     "road", "isotropic", "psd")
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg"}), "f"), "road.file", "OpenCRG")


def test_a_grid_csv_with_a_byte_order_mark_is_a_grid_and_a_narrow_one_names_no_crg_key(tmp_path, one_line_exit_2):
    u, v, z = _grid(nu=1201, nv=41)
    text = "x_m,y_m,z_m\n" + "".join(f"{a!r},{b!r},{float(z[i, j])!r}\n" for i, a in enumerate(u.tolist())
                                     for j, b in enumerate(v.tolist()))
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + text.encode())
    assert _gen(tmp_path, _cfg(tmp_path, {"profile": "file", "file": str(bom)}), "a").exit_code == 0
    narrow = tmp_path / "narrow.csv"
    narrow.write_text("x_m,y_m,z_m\n" + "".join(
        f"{a!r},{b!r},0.0\n" for a in u.tolist() for b in (-0.05, 0.0, 0.05)))
    res = _gen(tmp_path, _cfg(tmp_path, {"profile": "file", "file": str(narrow)}, "n.yaml"), "b")
    one_line_exit_2(res, "narrow.csv", "give a wider grid")
    assert "lateral_offset_m" not in res.output
