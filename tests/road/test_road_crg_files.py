"""Measured roads as users have them (issue 34, part 5): the ASAM OpenCRG standard's own sample
files, and each rule that lets tirerr read them.

References, each independent of pycrg and of tirerr's grid code: the files' bytes decoded here
(the text format's 10-character fields, the binary format's big-endian float32 records),
OpenCRG's NaN modes written out in numpy, and linear interpolation by numpy.interp.

The files (tirerr_cli/data/roads/README.md): handmade_straight.crg (crg-txt) and
belgian_block.crg (the intact copy, c-api/demo/bin), from github.com/asam-ev/OpenCRG at
6eeb2cd567903fe1e89fcf54cbcb8ff16e42f23f, Apache-2.0. The repository's crg-bin/belgian_block.crg
is damaged (its binary records lost the CR of every CR LF pair); the test rebuilds it from the
intact copy and its own header (tests/road/data) and checks it byte for byte by its git blob.
"""

import hashlib
import logging
import math
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import ConfigError, load_config, section
from tirerr_cli.road.grid import (
    MAX_STEP_M,
    RoadGrid,
    check_heights,
    fill_nearest_along_v,
    read_crg,
)
from tirerr_cli.road.sections import road_sections
from tirerr_cli.road.stage import build_road
from tirerr_cli.road.surface_roads import band_half_width_m, measured_strip

ROOT = Path(__file__).resolve().parents[2]
ROADS = ROOT / "tirerr_cli" / "data" / "roads"
HANDMADE = ROADS / "handmade_straight.crg"
BELGIAN = ROADS / "belgian_block.crg"
CRG_BIN_HEADER = Path(__file__).parent / "data" / "belgian_block_crg-bin_header.txt"
CRG_BIN_BLOB = "fa4e3e94595f6b5f8a71b831e356f31a3bd2edc1"  # git blob of crg-bin/belgian_block.crg
runner = CliRunner()


@pytest.fixture
def pycrg():
    return pytest.importorskip("pycrg")


# --- independent readers ---------------------------------------------------------------------


def _data_start(raw: bytes) -> int:
    """First byte after the $$$$ separator line that ends an OpenCRG header."""
    return raw.index(b"\n", raw.index(b"\n$$$$") + 1) + 1


def _decode_text(path: Path, nv: int) -> np.ndarray:
    """LRFI records: 10-character fields, one row per record, '*...' for a missing value."""
    lines = path.read_bytes()[_data_start(path.read_bytes()):].decode().splitlines()
    rows = []
    for line in lines:
        if line.strip():
            f = [line[10 * k: 10 * k + 10] for k in range(nv)]
            rows.append([math.nan if s.strip().startswith("*") else float(s) for s in f])
    return np.array(rows)


def _decode_krbi(raw: bytes, n_rows: int, n_channels: int) -> np.ndarray:
    """KRBI records: big-endian float32, one record of n_channels per cross section."""
    j = _data_start(raw)
    a = np.frombuffer(raw[j: j + 4 * n_rows * n_channels], dtype=">f4")
    with np.errstate(invalid="ignore"):  # NaN's bit patterns
        return a.reshape(n_rows, n_channels).astype(np.float64)


def _git_blob_sha1(data: bytes) -> str:
    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


def _damaged_crg_bin() -> bytes:
    """The ASAM repository's crg-bin/belgian_block.crg: its own header, then the intact data with
    every CR LF turned into LF (what a line-ending conversion does), and a final LF."""
    good = BELGIAN.read_bytes()
    return CRG_BIN_HEADER.read_bytes() + good[_data_start(good):].replace(b"\r\n", b"\n") + b"\n"


def _write_text_crg(path: Path, z: np.ndarray, du: float, v: np.ndarray, u0: float = 0.0) -> None:
    """A small LRFI file in handmade_straight.crg's layout (up to 8 long sections)."""
    nu, nv = z.shape
    assert nv <= 8
    head = [
        "$ROAD_CRG",
        f"REFERENCE_LINE_START_U = {float(u0)!r}",
        f"REFERENCE_LINE_END_U = {float(u0 + du * (nu - 1))!r}",
        f"REFERENCE_LINE_INCREMENT = {float(du)!r}",
        f"LONG_SECTION_V_RIGHT = {float(v[0])!r}",
        f"LONG_SECTION_V_LEFT = {float(v[-1])!r}",
        f"LONG_SECTION_V_INCREMENT = {float(v[1] - v[0])!r}",
        "$",
        "$KD_Definition",
        "#:LRFI",
        "U:reference line u,m,0,1.0",
        *[f"D:long section {k + 1},m" for k in range(nv)],
        "$",
        "$ROAD_CRG_MODS",  # an empty modifiers section: the data stay where they are
        "$",
        "$" * 80,
    ]
    body = ["".join(" *missing*" if math.isnan(x) else f"{x:10.6f}" if abs(x) < 1e3 else f"{x:10.3E}"
                    for x in row) for row in z]
    path.write_text("\n".join(head + body) + "\n")


# --- the quick-start tyre on a measured grid --------------------------------------------------

ROAD = {"spacing_mm": 10.0, "transition_length_m": 1.0, "calc_revolutions": 1, "run_out_m": 0.3}
V7 = np.array([-0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.15])  # -0.15 .. 0.15 m: the strip (±0.129 m) and the band (±0.093 m)


def _cfg(tmp_path, road, name="cfg.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump({"name": "crg", "tyre": {"size": "235/60R18"},
                                 "road": {**ROAD, **road}}))
    return p


def _gen(tmp_path, cfg, out="run"):
    return runner.invoke(app, ["gen-road", str(cfg), "--out", str(tmp_path / out)])


def _smooth(nu=201, du=0.02, nv=7):
    """Heights of a few mm with structure in u and v."""
    u = du * np.arange(nu)[:, None]
    y = V7[None, :nv]
    z = 3e-3 * np.sin(2 * np.pi * u / 0.9) * np.cos(2 * np.pi * y / 0.5) + 1e-3 * y
    return np.vectorize(lambda h: float(f"{h:.6f}"))(z)  # exactly the text the file holds


def test_the_band_is_the_tread_half_width_plus_5_mm(tmp_path):
    cfg = load_config(_cfg(tmp_path, {}))
    assert band_half_width_m(cfg) == pytest.approx(0.5 * 0.75 * 0.235 + 0.005, rel=1e-12)


# --- 1. the two ASAM sample files --------------------------------------------------------------


def test_handmade_straight_reads_as_its_text_and_its_edge_nan_are_ignored(tmp_path, pycrg):
    ref = _decode_text(HANDMADE, 7)
    assert ref.shape == (23, 7)
    assert np.isnan(ref).sum() == 3 and np.all(np.isnan(ref)[:, 1:-1] == 0)  # only at v = ±1.5 m
    g = read_crg(HANDMADE)
    np.testing.assert_array_equal(g.u_m, np.arange(23.0))
    np.testing.assert_allclose(g.v_m, 0.5 * np.arange(-3, 4), atol=1e-12)
    assert np.array_equal(np.isnan(g.z_m), np.isnan(ref))
    f32 = ref.astype(np.float32).astype(np.float64)
    np.testing.assert_array_equal(g.z_m[~np.isnan(ref)], f32[~np.isnan(ref)])

    res = runner.invoke(app, ["gen-road", str(ROOT / "configs" / "crg_handmade_straight.yaml"),
                              "--out", str(tmp_path / "hs")])
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "hs" / "road.h5") as f:
        x, y, zs = f["surface/x_m"][()], f["surface/y_m"][()], f["surface/z_m"][()]
        a = dict(f.attrs)
    # the strip: v = -1..1 m (the columns around ±0.129 m and one beyond each); the road uses
    # u = 0..10 m (9.59 m after the flat length), so the datum is the mean of those 5 x 11 heights
    np.testing.assert_allclose(y, [-1.0, -0.5, 0.0, 0.5, 1.0], atol=1e-12)
    rough = a["calc_start_m"] + a["calc_length_m"] + a["run_out_m"] - a["flat_length_m"]
    assert 9 < rough < 10
    datum = f32[:11, 1:6].mean()
    sel = (x > a["calc_start_m"]) & (x < a["calc_start_m"] + a["calc_length_m"])
    for j in range(5):
        want = np.interp(x[sel] - a["flat_length_m"], np.arange(23.0), f32[:, 1 + j]) - datum
        np.testing.assert_allclose(zs[sel, j], want, rtol=0, atol=1e-12)
    assert np.isfinite(a["iri_m_per_km"]) and a["iri_m_per_km"] > 0


def test_belgian_block_reads_as_its_bytes_curved_with_one_warning(tmp_path, tirerr_log, pycrg):
    raw = BELGIAN.read_bytes()
    assert _git_blob_sha1(raw) == "2f656f174c495ee4dde64990776c8582bde30d4f"  # c-api/demo/bin
    rec = _decode_krbi(raw, 1001, 342)  # channel 0: the heading, then 341 long sections
    ref = rec[:, 1:]
    g = read_crg(BELGIAN)
    assert g.z_m.shape == (1001, 341)
    np.testing.assert_allclose(g.u_m[[0, -1]], [730.0, 740.0], atol=1e-9)
    np.testing.assert_allclose(g.v_m[[0, -1]], [-1.7, 1.7], atol=1e-9)
    assert np.array_equal(np.isnan(g.z_m), np.isnan(ref))
    np.testing.assert_array_equal(g.z_m[~np.isnan(ref)], ref[~np.isnan(ref)])
    fin = ref[np.isfinite(ref)]
    assert 2.0 < fin.min() and fin.max() < 2.2  # pavé heights about 2.1 m above the datum
    assert not np.isnan(ref[:, np.abs(g.v_m) <= 0.2]).any()  # no NaN near the centre line
    warned = [r.getMessage() for r in tirerr_log if r.levelno == logging.WARNING]
    assert len(warned) == 1 and "reference line is curved" in warned[0]
    assert "heading changes by 0.3475 rad" in warned[0]

    tirerr_log.clear()
    cfg = load_config(ROOT / "configs" / "crg_belgian_block.yaml")
    road = build_road(cfg)
    warned = [r.getMessage() for r in tirerr_log if r.levelno == logging.WARNING]
    assert len(warned) == 1 and "its curvature is not" in warned[0]
    sec, prof = road.sections, road.profile
    assert sec.rough_length_m == pytest.approx(9.59, abs=0.01)  # fits in the file's 10 m
    # the strip is v = -0.14..0.14 m; the road uses u = 730..739.6 m (960 cross sections)
    cols = np.flatnonzero(np.abs(g.v_m) <= 0.14 + 1e-9)
    np.testing.assert_allclose(prof.surface_y_m, g.v_m[cols], atol=1e-9)
    datum = ref[:960][:, cols].mean()
    assert datum == pytest.approx(2.1, abs=0.05)
    x = prof.x_m
    sel = (x > sec.calc_start_m) & (x < sec.calc_end_m)
    c = int(np.flatnonzero(np.abs(prof.surface_y_m) < 1e-9)[0])
    want = np.interp(x[sel] - sec.flat_length_m, g.u_m - 730.0, ref[:, cols[c]]) - datum
    np.testing.assert_allclose(prof.surface_z_m[sel, c], want, rtol=0, atol=1e-9)
    assert np.abs(prof.surface_z_m).max() < 0.1  # roughness, not a 2.1 m ramp
    assert 10.0 < road.iri_m_per_km < 1e3


def test_belgian_block_shorter_than_the_run_is_refused_with_both_lengths(tmp_path, pycrg, one_line_exit_2):
    p = tmp_path / "long.yaml"
    p.write_text(yaml.safe_dump({"extends": str(ROOT / "configs" / "crg_belgian_block.yaml"),
                                 "road": {"calc_revolutions": 4}}))
    need = 5 * math.pi * 0.7392 + 0.3  # 1 + 4 revolutions of the 235/60R18 and the run-out
    out = one_line_exit_2(_gen(tmp_path, p), "belgian_block.crg", "the grid is 10.000 m long",
                           f"the road needs {need:.3f} m after the flat length")
    assert out.count("error:") == 1


def test_the_asam_crg_bin_copy_is_damaged_in_the_file_and_refused(tmp_path, pycrg, one_line_exit_2):
    raw = _damaged_crg_bin()
    assert _git_blob_sha1(raw) == CRG_BIN_BLOB  # the repository's file, byte for byte
    bad = tmp_path / "belgian_block.crg"
    bad.write_bytes(raw)
    # the values near 3.4e38 are in the file's bytes (decoded here without pycrg), and pycrg
    # returns exactly those: from the first lost CR on, each record is read out of step
    ref = _decode_krbi(raw, 1001, 342)[:, 1:]
    assert np.nanmax(np.abs(ref)) > 3e38
    good = _decode_krbi(BELGIAN.read_bytes(), 1001, 342)[:, 1:]
    same_rows = np.all((ref == good) | (np.isnan(ref) & np.isnan(good)), axis=1)
    first_off = int(np.flatnonzero(~same_rows)[0])
    assert 0 < first_off < 200 and np.all(same_rows[:first_off])
    g = read_crg(bad)
    assert np.array_equal(np.isnan(g.z_m), np.isnan(ref))
    np.testing.assert_array_equal(g.z_m[~np.isnan(ref)], ref[~np.isnan(ref)])

    p = tmp_path / "damaged.yaml"
    p.write_text(yaml.safe_dump({"extends": str(ROOT / "configs" / "crg_belgian_block.yaml"),
                                 "road": {"file": str(bad)}}))
    cols = np.abs(g.v_m) <= 0.14 + 1e-9
    used = ref[:960][:, cols]
    bad_pts = np.abs(used) > 1e4
    i = int(np.argwhere(bad_pts)[0][0])
    one_line_exit_2(_gen(tmp_path, p), f"road.file {bad}",
                     f"{int(bad_pts.sum())} of the {used.size} heights under the tyre are not road "
                     "heights", f"u = {g.u_m[i]:.6g} m", "line-ending conversion")


# --- 2. the band rule and nan_mode ------------------------------------------------------------


def test_nan_outside_the_band_is_ignored_and_takes_the_nearest_height(tmp_path, pycrg):
    z = _smooth()
    z[:, 0] = np.nan  # v = -0.15 m: in the strip, outside the band (±0.093 m and the ±0.1 columns)
    z[40, -1] = np.nan
    p = tmp_path / "edge.crg"
    _write_text_crg(p, z, 0.02, V7)
    cfg = load_config(_cfg(tmp_path, {"profile": "crg", "file": str(p)}))
    strip, datum = measured_strip(cfg, road_sections(cfg))
    z32 = read_crg(p).z_m  # the file's heights (OpenCRG's default modifiers applied)
    assert np.array_equal(np.isnan(z32), np.isnan(z))
    np.testing.assert_array_equal(strip.z_m[:, 0], z32[: strip.z_m.shape[0], 1])
    assert strip.z_m[40, -1] == z32[40, -2]
    np.testing.assert_array_equal(strip.z_m[:, 1:-1], z32[: strip.z_m.shape[0], 1:-1])
    assert datum == pytest.approx(strip.z_m.mean(), rel=1e-12)
    assert _gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(p)})).exit_code == 0


def test_nan_in_the_band_is_refused_with_count_and_place_or_filled_by_nan_mode(tmp_path, pycrg, one_line_exit_2):
    z = _smooth()
    z[50, 4] = z[51, 4] = np.nan  # v = 0.05 m, u = 1.0 and 1.02 m: inside the band
    z[190, 3] = np.nan  # u = 3.8 m: past the 3.63 m the run uses, never read
    p = tmp_path / "hole.crg"
    _write_text_crg(p, z, 0.02, V7)
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(p)})),
                     f"road.file {p}", "2 heights are missing (NaN) in the band the tyre covers",
                     "v = -0.1..0.1 m", "u = 1 m, v = 0.05 m", "road.crg.nan_mode")
    z32 = read_crg(p).z_m  # the file's heights (OpenCRG's default modifiers applied)
    for mode, want in (("keep_last", z32[50:52, 3]), ("set_zero", [0.0, 0.0])):
        cfg = load_config(_cfg(tmp_path, {"profile": "crg", "file": str(p),
                                          "crg": {"nan_mode": mode}}, f"{mode}.yaml"))
        strip, _ = measured_strip(cfg, road_sections(cfg))
        np.testing.assert_array_equal(strip.z_m[50:52, 4], want)  # keep_last: v = 0 m's heights
        assert not np.isnan(strip.z_m).any()
        ok = np.ones_like(z, bool)
        ok[50:52, 4] = False
        n = strip.z_m.shape[0]
        np.testing.assert_array_equal(strip.z_m[ok[:n]], z32[:n][ok[:n]])
        res = _gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(p),
                                             "crg": {"nan_mode": mode}}, f"{mode}.yaml"), mode)
        assert res.exit_code == 0, res.output


def test_nan_mode_enters_the_hash_of_measured_roads_only(tmp_path):
    other = load_config(_cfg(tmp_path, {"profile": "psd"}, "a.yaml"))
    assert other.road.crg.nan_mode == "refuse"
    assert section(other, "road")["crg"] == {"lateral_offset_m": 0.0}  # the hash it had
    for i, extra in enumerate(({"profile": "crg", "file": "x.crg"}, {"profile": "file", "file": "x.csv"})):
        cfg = load_config(_cfg(tmp_path, extra, f"m{i}.yaml"))
        assert section(cfg, "road")["crg"] == {"lateral_offset_m": 0.0, "nan_mode": "refuse"}
    last = load_config(_cfg(tmp_path, {"profile": "crg", "file": "x.crg",
                                       "crg": {"nan_mode": "keep_last"}}, "b.yaml"))
    assert section(last, "road")["crg"]["nan_mode"] == "keep_last"
    with pytest.raises(ConfigError, match="nan_mode"):
        load_config(_cfg(tmp_path, {"profile": "crg", "file": "x.crg", "crg": {"nan_mode": "fill"}}, "c.yaml"))


def test_fill_nearest_along_v():
    n = np.nan
    z = np.array([[n, 1.0, n, n, 4.0, n], [n, n, n, n, n, n], [2.0, n, 3.0, n, n, n]])
    want = np.array([[1.0, 1.0, 1.0, 4.0, 4.0, 4.0], [n] * 6, [2.0, 2.0, 3.0, 3.0, 3.0, 3.0]])
    np.testing.assert_array_equal(fill_nearest_along_v(z), want)  # a tie takes the lower v


# --- 3. non-physical heights ------------------------------------------------------------------


def test_non_physical_heights_are_refused_with_count_and_place(tmp_path, pycrg, one_line_exit_2):
    z = _smooth()
    z[60, 3] = 3.4e38  # OpenCRG's float limit: no road height
    z[70, 0] = -3.3e38  # outside the band, but the strip reaches the solver
    p = tmp_path / "big.crg"
    _write_text_crg(p, z, 0.02, V7)
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(p)})),
                     f"road.file {p}", "2 of the 1281 heights under the tyre are not road heights",
                     "(|z| > 10000 m)", "u = 1.2 m, v = 0 m")


def test_a_step_no_tyre_rolls_over_is_refused(tmp_path, pycrg, one_line_exit_2):
    z = _smooth()
    z[80, 3] += 0.5  # one point 0.5 m up: four steps to its neighbours
    p = tmp_path / "step.crg"
    _write_text_crg(p, z, 0.02, V7)
    one_line_exit_2(_gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(p)})),
                     f"road.file {p}", f"4 steps of more than {MAX_STEP_M:g} m", "u = 1.58 m, v = 0 m",
                     "u = 1.6 m, v = 0 m")
    z[80, 3] -= 0.5 - 0.9 * MAX_STEP_M  # just under the bound: a road
    _write_text_crg(p, z, 0.02, V7)
    assert _gen(tmp_path, _cfg(tmp_path, {"profile": "crg", "file": str(p)}), "ok").exit_code == 0


def test_check_heights_reports_file_coordinates_and_leaves_nan_to_the_band_rule():
    u, v = 0.5 * np.arange(3), np.array([-0.1, 0.0, 0.1])
    z = np.zeros((3, 3))
    z[0, 0] = np.nan
    check_heights(RoadGrid(u, v, z, "t"), "here")
    z[2, 1] = -np.inf
    with pytest.raises(ConfigError, match=r"here: 1 of the 9 heights .* at u = 1 m, v = 0.3 m"):
        check_heights(RoadGrid(u, v, z, "t"), "here", v_offset_m=0.3)


# --- 4. pycrg missing -------------------------------------------------------------------------


def test_gen_road_without_pycrg_says_how_to_install_it(tmp_path, monkeypatch, one_line_exit_2):
    monkeypatch.setitem(sys.modules, "pycrg", None)  # `import pycrg` raises ImportError
    one_line_exit_2(_gen(tmp_path, ROOT / "configs" / "crg_handmade_straight.yaml"),
                     "road.profile: crg needs the optional package pycrg", "pip install")


def test_a_curved_file_filled_by_nan_mode_warns_once(tmp_path, tirerr_log, pycrg):
    z = _smooth()
    z[30, :3] = np.nan  # a border run (as pycrg writes NaN) reaching v = -0.05 m, in the band
    p = tmp_path / "curved_hole.crg"
    pycrg.write(p, z, 0.02, V7, phi=np.linspace(0.0, 0.05, z.shape[0] - 1))
    cfg = load_config(_cfg(tmp_path, {"profile": "crg", "file": str(p), "crg": {"nan_mode": "keep_last"}}))
    strip, _ = measured_strip(cfg, road_sections(cfg))
    assert np.all(strip.z_m[30, :3] == strip.z_m[30, 3])  # the first height to their left
    warned = [r.getMessage() for r in tirerr_log if r.levelno == logging.WARNING]
    assert len(warned) == 1 and "reference line is curved" in warned[0]
