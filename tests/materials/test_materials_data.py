"""Bad material test data: exit status 2 with the file and line named (CONTRACT: bad input)."""

from pathlib import Path

import numpy as np
import pytest
from materials_helpers import write_csv
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import ConfigError
from tirerr_cli.materials.data import read_curve, read_relaxation

GOOD_U = [(0.0, 0.0), (0.25, 0.3), (0.5, 0.5), (0.75, 0.7), (1.0, 0.95)]
GOOD_R = [(0.0, 1.0), (0.01, 0.95), (0.1, 0.9), (1.0, 0.85), (10.0, 0.8), (100.0, 0.78)]


def make_config(tmp: Path, uni_rows=GOOD_U, rel_rows=GOOD_R, uni_header="strain,nominal_stress_mpa",
                rel_header="time_s,normalized_stress", extra="") -> Path:
    write_csv(tmp / "u.csv", uni_header, uni_rows)
    write_csv(tmp / "r.csv", rel_header, rel_rows)
    cfg = tmp / "run.yaml"
    cfg.write_text(
        "name: bad\nmaterials:\n  rubbers:\n    tread:\n      uniaxial_csv: u.csv\n"
        "      relaxation_csv: r.csv\n      compare_models: [yeoh]\n" + extra
    )
    return cfg


def run_cli(cfg: Path, tmp: Path):
    return CliRunner().invoke(app, ["fit-materials", str(cfg), "--out", str(tmp / "out")])


def assert_bad(res, *needles):
    assert res.exit_code == 2, res.output
    out = " ".join(res.output.split())  # rich may wrap long lines
    for n in needles:
        assert n in out, (n, res.output)
    assert "Traceback" not in res.output


def test_good_files_pass(tmp_path):
    res = run_cli(make_config(tmp_path), tmp_path)
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out" / "materials.h5").is_file()


def test_missing_column(tmp_path):
    cfg = make_config(tmp_path, uni_header="strain", uni_rows=[(0.1,), (0.2,)])
    assert_bad(run_cli(cfg, tmp_path), "u.csv:2:", "allowed: stretch,nominal_stress_mpa or strain,nominal_stress_mpa")


def test_missing_value_on_a_line(tmp_path):
    rows = GOOD_U[:2] + [(0.5,)] + GOOD_U[3:]
    assert_bad(run_cli(make_config(tmp_path, uni_rows=rows), tmp_path), "u.csv:5:", "expected 2")


def test_nan_stress(tmp_path):
    rows = GOOD_U[:3] + [(0.75, "nan")] + GOOD_U[4:]
    # line 1 comment, 2 header, data from line 3: the 4th data row is line 6
    assert_bad(run_cli(make_config(tmp_path, uni_rows=rows), tmp_path), "u.csv:6:", "finite")


def test_not_a_number(tmp_path):
    rows = GOOD_U[:1] + [(0.25, "0.3MPa")] + GOOD_U[2:]
    assert_bad(run_cli(make_config(tmp_path, uni_rows=rows), tmp_path), "u.csv:4:", "not a number")


def test_non_monotonic_stretch(tmp_path):
    rows = [(0.0, 0.0), (0.25, 0.3), (0.5, 0.5), (0.45, 0.48), (1.0, 0.95)]
    assert_bad(run_cli(make_config(tmp_path, uni_rows=rows), tmp_path), "u.csv:6:", "strictly increasing")


def test_nonpositive_stretch(tmp_path):
    rows = [(-1.0, -5.0)] + GOOD_U
    assert_bad(run_cli(make_config(tmp_path, uni_rows=rows), tmp_path), "u.csv:3:", "stretch > 0")


def test_negative_time(tmp_path):
    rows = [(-0.5, 1.0)] + GOOD_R[1:]
    assert_bad(run_cli(make_config(tmp_path, rel_rows=rows), tmp_path), "r.csv:3:", "time_s >= 0")


def test_time_not_increasing(tmp_path):
    rows = GOOD_R[:3] + [(0.1, 0.88)] + GOOD_R[4:]
    assert_bad(run_cli(make_config(tmp_path, rel_rows=rows), tmp_path), "r.csv:6:", "strictly increasing")


def test_normalised_stress_above_one(tmp_path):
    rows = GOOD_R[:2] + [(0.1, 1.02)] + GOOD_R[3:]
    assert_bad(run_cli(make_config(tmp_path, rel_rows=rows), tmp_path), "r.csv:5:", "normalized_stress <= 1")


def test_wrong_relaxation_header(tmp_path):
    cfg = make_config(tmp_path, rel_header="time,stress")
    assert_bad(run_cli(cfg, tmp_path), "r.csv:2:", "time_s,normalized_stress")


def test_missing_file(tmp_path):
    cfg = make_config(tmp_path)
    (tmp_path / "r.csv").unlink()
    assert_bad(run_cli(cfg, tmp_path), "materials.rubbers.tread.relaxation_csv", "r.csv", "not found")


def test_too_few_points(tmp_path):
    cfg = make_config(tmp_path, uni_rows=[(0.0, 0.0), (0.5, 0.5), (1.0, 0.9)])
    assert_bad(run_cli(cfg, tmp_path), "u.csv", "at least 3")


def test_fit_modes_needs_its_file(tmp_path):
    cfg = make_config(tmp_path, extra="      fit_modes: [uniaxial, equibiaxial]\n")
    assert_bad(run_cli(cfg, tmp_path), "materials.rubbers.tread", "equibiaxial_csv is not given")


def test_negative_stress_gives_clear_error(tmp_path):
    rows = [(s, -v) for s, v in GOOD_U]
    assert_bad(run_cli(make_config(tmp_path, uni_rows=rows), tmp_path), "u.csv", "C10")


def test_no_half_written_artefact_on_bad_data(tmp_path):
    rows = GOOD_R[:2] + [(0.1, 1.5)] + GOOD_R[3:]
    run_cli(make_config(tmp_path, rel_rows=rows), tmp_path)
    out = tmp_path / "out"
    assert not (out / "materials.h5").exists()
    assert not list(out.glob(".materials.h5.tmp*")) if out.exists() else True


def test_readers_strain_and_stretch_headers(tmp_path):
    a = read_curve(write_csv(tmp_path / "a.csv", "strain,nominal_stress_mpa", GOOD_U), "uniaxial")
    b = read_curve(write_csv(tmp_path / "b.csv", "stretch,nominal_stress_mpa", [(1 + s, v) for s, v in GOOD_U]), "uniaxial")
    np.testing.assert_allclose(a.stretch, b.stretch)
    np.testing.assert_allclose(a.stress_mpa, b.stress_mpa)
    with pytest.raises(ConfigError, match=r"c.csv: data file not found"):
        read_relaxation(tmp_path / "c.csv")


def test_shipped_data_files_read_cleanly(data_dir):
    for p in sorted(data_dir.glob("treloar1944_*.csv")) + sorted((data_dir / "compounds").glob("*_uniaxial.csv")):
        c = read_curve(p, "uniaxial")
        assert c.stretch.size >= 10
        assert "Treloar" in c.header or "REPRESENTATIVE, NOT MEASURED" in c.header
    for p in sorted((data_dir / "compounds").glob("*_relaxation.csv")):
        r = read_relaxation(p)
        assert r.time_s[0] <= 1e-4 and r.time_s[-1] >= 950
        assert "REPRESENTATIVE, NOT MEASURED" in r.header
