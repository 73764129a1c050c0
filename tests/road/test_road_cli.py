"""gen-road through the CLI: bad input exits 2 naming the key; road.h5 has the contract names."""

import math

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import validate
from tirerr_cli.road.report import section
from tirerr_cli.road.sections import road_sections

runner = CliRunner()

SMALL = {"name": "small", "road": {"surface": "rough_runway", "seed": 11, "spacing_mm": 10.0}}


def write_cfg(tmp_path, data=SMALL, name="cfg.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


def gen(tmp_path, *args, cfg=None, out="run"):
    cfg = cfg or write_cfg(tmp_path)
    return runner.invoke(app, ["gen-road", str(cfg), "--out", str(tmp_path / out), *args])


@pytest.mark.parametrize(
    "sets, key, extra",
    [
        (
            ["road.band_cycles_per_m=[0.1, 60]"],
            "road.band_cycles_per_m",
            "Nyquist",
        ),  # 10 mm -> 50 cycles/m
        (
            ["road.spacing_mm=20", "road.band_cycles_per_m=[0.1, 30]"],
            "road.band_cycles_per_m",
            "Nyquist",
        ),
        (["road.band_cycles_per_m=[2, 1]"], "road.band_cycles_per_m", "lo < hi"),
        (["road.band_cycles_per_m=[1, 1]"], "road.band_cycles_per_m", "lo < hi"),
        (["road.surface=moon"], "road.surface", "iso8608_H"),
        (["road.flat_length_m=-1"], "road.flat_length_m", ">= 0"),
        (["road.transition_length_m=-0.5"], "road.transition_length_m", ">= 0"),
        (["road.run_out_m=-2"], "road.run_out_m", "greater than or equal to 0"),
        (["road.cleat.corner_radius_mm=20"], "road.cleat", "corner_radius_mm"),
        (["road.profile=file"], "road.file", "x_m,z_m"),
    ],
)
def test_bad_input_exit_2_names_the_key(tmp_path, sets, key, extra):
    res = gen(tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.exit_code == 2, res.output
    out = " ".join(res.output.split())
    assert key in out and extra in out
    assert "Traceback" not in res.output
    assert not (tmp_path / "run" / "road.h5").exists()


def test_unknown_surface_lists_valid_names(tmp_path):
    res = gen(tmp_path, "--set", "road.surface=moon")
    out = " ".join(res.output.split())
    for name in ("smooth_runway", "plowed_field", "iso8608_A", "iso8608_H"):
        assert name in out


def test_missing_file_exit_2(tmp_path):
    res = gen(tmp_path, "--set", "road.profile=file", "--set", f"road.file={tmp_path / 'nope.csv'}")
    assert res.exit_code == 2
    out = " ".join(res.output.split())
    assert "road.file" in out and "nope.csv" in out and "not found" in out


def test_bad_file_exit_2_with_line_number(tmp_path):
    (tmp_path / "prof.csv").write_text("# measured\nx_m,z_m\n0.0,0.0\n0.5,0.001\n0.5,0.002\n")
    cfg = write_cfg(
        tmp_path, {"road": {"profile": "file", "file": "prof.csv"}}
    )  # relative to the YAML
    res = gen(tmp_path, cfg=cfg)
    assert res.exit_code == 2
    out = " ".join(res.output.split())
    assert "road.file" in out and "prof.csv:5" in out and "strictly increasing" in out


CONTRACT_ATTRS = (
    "flat_length_m",
    "transition_length_m",
    "calc_start_m",
    "surface",
    "seed",
    "iri_m_per_km",
    "calc_length_m",
    "total_length_m",
)


def test_end_to_end_writes_the_contract_and_is_reproducible(tmp_path):
    res = gen(tmp_path)
    assert res.exit_code == 0, res.output
    path = tmp_path / "run" / "road.h5"
    with h5py.File(path, "r") as f:
        for k in CONTRACT_ATTRS + ("tirerr_version", "stage", "created_utc", "inputs_sha256"):
            assert k in f.attrs, k
        x, z = f["profile/x_m"][()], f["profile/z_m"][()]
        n, tgt, est = (f[f"psd/{k}"][()] for k in ("n_cycles_per_m", "target_m3", "estimate_m3"))
        a = dict(f.attrs)
        assert "config_yaml" in f
    assert x.ndim == 1 and x.shape == z.shape and np.all(np.diff(x) > 0)
    assert n.shape == tgt.shape == est.shape
    assert a["surface"] == "rough_runway" and a["seed"] == 11
    cfg = validate(SMALL)
    sec = road_sections(cfg)
    assert a["calc_length_m"] == pytest.approx(3 * math.pi * 0.7392)
    assert a["calc_start_m"] == pytest.approx(a["flat_length_m"] + a["transition_length_m"])
    assert a["flat_length_m"] == pytest.approx(sec.flat_length_m)
    assert (
        a["total_length_m"] == pytest.approx(x[-1])
        and x[-1] >= a["calc_start_m"] + a["calc_length_m"] + 1.0
    )
    assert np.all(z[x <= a["flat_length_m"]] == 0)
    assert 1.0 < a["iri_m_per_km"] < 100.0  # a rough runway is rough
    band = (n >= 0.09) & (n <= 4.5)
    assert np.all(tgt[~band] == 0) and np.all(tgt[band] > 0)
    # the stored estimate follows its target in band (one record: within a factor ~2 per bin,
    # and its band-average within 15 %)
    assert np.mean(est[band]) / np.mean(tgt[band]) == pytest.approx(1.0, rel=0.15)

    res2 = gen(tmp_path, out="run2")
    assert res2.exit_code == 0
    with h5py.File(tmp_path / "run2" / "road.h5", "r") as f:
        assert f["profile/z_m"][()].tobytes() == z.tobytes()
        assert f["profile/x_m"][()].tobytes() == x.tobytes()
        assert f.attrs["inputs_sha256"] == a["inputs_sha256"]

    # another seed: another road, same sections
    res3 = gen(tmp_path, "--set", "road.seed=12", out="run3")
    assert res3.exit_code == 0
    with h5py.File(tmp_path / "run3" / "road.h5", "r") as f:
        z3 = f["profile/z_m"][()]
    assert z3.shape == z.shape and not np.allclose(z3, z)

    # the report section renders from the artefact
    fig_dir = tmp_path / "run" / "report"
    fig_dir.mkdir()
    s = section(cfg, tmp_path / "run", fig_dir)
    assert s is not None and "IRI" in s.html
    for png, _ in s.figures:
        assert (fig_dir / png).stat().st_size > 1000
    assert section(cfg, tmp_path / "nowhere", fig_dir) is None


@pytest.mark.parametrize("profile", ["flat", "cleat"])
def test_flat_and_cleat_roads(tmp_path, profile):
    res = gen(tmp_path, "--set", f"road.profile={profile}", "--set", "road.flat_length_m=2.0")
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "run" / "road.h5", "r") as f:
        z, x = f["profile/z_m"][()], f["profile/x_m"][()]
        assert f.attrs["surface"] == profile
        if profile == "flat":
            assert not np.any(z) and f.attrs["iri_m_per_km"] == 0.0
            assert not np.any(f["psd/target_m3"][()])
        else:
            assert z.max() == pytest.approx(0.010) and x[z > 0].min() >= 2.0
            assert np.all(np.isnan(f["psd/target_m3"][()]))
    fig_dir = tmp_path / "rep"
    fig_dir.mkdir()
    assert section(validate({}), tmp_path / "run", fig_dir) is not None


def test_file_road_end_to_end(tmp_path):
    xs = np.arange(0.0, 40.0, 0.05)
    (tmp_path / "prof.csv").write_text(
        "x_m,z_m\n" + "\n".join(f"{a:.4f},{0.005 * math.sin(a):.8f}" for a in xs)
    )
    cfg = write_cfg(
        tmp_path, {"road": {"profile": "file", "file": "prof.csv", "flat_length_m": 1.0}}
    )
    res = gen(tmp_path, cfg=cfg)
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "run" / "road.h5", "r") as f:
        assert f.attrs["surface"] == "file" and f.attrs["iri_m_per_km"] > 0
