"""tirerr sweep: grid runs in worker processes, one failing point recorded, finished points
skipped, summary.csv in the contract's columns; the same grid on a Dask LocalCluster."""

import csv
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from tirerr_cli.cli import app

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow
runner = CliRunner()

CONTRACT_COLS = ["rr_effective_n", "crr_effective", "rr_signed_mean_n", "flat_length_m",
                 "transition_length_m", "crr_signed", "crr_tyre_loss", "crr_damper", "iri_m_per_km",
                 "contact_loss_fraction", "damper_linear_ratio", "wall_s", "invocation_wall_s", "status"]


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    base = d / "base.yaml"
    base.write_text(yaml.safe_dump({
        "extends": str(ROOT / "configs" / "tiny.yaml"),
        "road": {"calc_revolutions": 1, "transition_length_m": 0.1, "run_out_m": 0.0},
    }))
    sw = d / "sw.yaml"
    # the second point's blow-up guard is set so tight that its simulate stage must fail
    sw.write_text(yaml.safe_dump({
        "name": "t", "base": "base.yaml", "workers": 2,
        "grid": {"simulation.energy_error_limit": [0.05, 1e-12]},
    }))
    return sw, d / "out"


def _rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_sweep_runs_grid_survives_failure_and_skips_finished(sweep_file):
    sw, out = sweep_file
    res = runner.invoke(app, ["sweep", str(sw), "--out", str(out)])
    assert res.exit_code == 0, res.output
    rows = _rows(out / "summary.csv")
    assert list(rows[0].keys()) == ["simulation.energy_error_limit"] + CONTRACT_COLS
    assert rows[0]["status"] == "ok" and float(rows[0]["crr_effective"]) > 0
    assert rows[1]["status"].startswith("failed") and "blew up" in rows[1]["status"]
    assert (out / "report" / "index.html").is_file()
    assert (out / "ensemble.csv").is_file()
    import h5py

    with h5py.File(out / "energy_error_limit-0.05" / "sim.h5") as f:
        sim_wall = float(f.attrs["wall_s"])
    # wall_s is the simulation's own time, from sim.h5; the invocation took longer (every stage)
    assert float(rows[0]["wall_s"]) == pytest.approx(sim_wall, abs=0.06)
    assert float(rows[0]["invocation_wall_s"]) > float(rows[0]["wall_s"])
    inv_first = float(rows[0]["invocation_wall_s"])
    res = runner.invoke(app, ["sweep", str(sw), "--out", str(out)])
    assert res.exit_code == 0
    again = _rows(out / "summary.csv")
    assert again[0]["status"] == "ok" and again[0]["crr_effective"] == rows[0]["crr_effective"]
    # every stage skipped (inputs unchanged): the invocation was short, the simulation's time stays
    assert float(again[0]["invocation_wall_s"]) < inv_first
    assert again[0]["wall_s"] == rows[0]["wall_s"]
    assert again[1]["wall_s"] == ""  # the failed point has no sim.h5


def test_sweep_on_dask_local_cluster(sweep_file):
    distributed = pytest.importorskip("distributed")
    sw, out = sweep_file
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cl:
        res = runner.invoke(app, ["sweep", str(sw), "--out", str(out), "--scheduler", cl.scheduler_address])
    assert res.exit_code == 0, res.output
    rows = _rows(out / "summary.csv")
    assert [r["status"][:6] for r in rows] == ["ok", "failed"]


def test_bad_sweep_file_exit_2(tmp_path):
    sw = tmp_path / "s.yaml"
    sw.write_text(yaml.safe_dump({"name": "x", "base": "nope.yaml", "grid": {"vehicle.speed_kmh": [30]}}))
    res = runner.invoke(app, ["sweep", str(sw)])
    assert res.exit_code == 2 and "base" in res.output
    sw.write_text(yaml.safe_dump({"name": "x", "base": str(ROOT / "configs" / "tiny.yaml"),
                                  "grid": {"vehicle.speed_kmh": [-30]}}))
    res = runner.invoke(app, ["sweep", str(sw)])
    assert res.exit_code == 2 and "vehicle.speed_kmh" in res.output


def test_history_overlay_without_any_sim_h5_draws_no_figure(tmp_path):
    """Points whose run folders lost their sim.h5 give no (empty) history figure and no
    matplotlib warning about a legend without lines."""
    import warnings

    from tirerr_cli.post.sweep_report import _history_overlay

    rows = [{"status": "ok", "run_dir": str(tmp_path / f"p{i}"), "road.cleat.height_mm": h}
            for i, h in enumerate((10, 20))]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _history_overlay(rows, ["road.cleat.height_mm"], tmp_path) == []
    assert not (tmp_path / "sweep_histories.png").exists()
