"""Upstream artefacts are input too: every stage x every artefact it reads x every kind of
damage ends in exit 2 with one line naming the file and the command that rebuilds it, no
traceback, and every other file of the run folder unchanged (issue: damaged inputs)."""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from tirerr_cli.cli import app

ROOT = Path(__file__).resolve().parents[2]
TINY = str(ROOT / "configs" / "tiny.yaml")

READS = {
    "build-mesh": ("materials.h5",),
    "characterize": ("materials.h5", "mesh.h5"),
    "simulate": ("materials.h5", "mesh.h5", "road.h5"),
    "postprocess": ("sim.h5", "road.h5", "mesh.h5"),
    "report": ("materials.h5", "mesh.h5", "road.h5", "sim.h5", "results.h5", "results.json"),
}
# an artefact of another stage to put in the place of each (the "wrong stage" case)
OTHER = {"materials.h5": "road.h5", "mesh.h5": "road.h5", "road.h5": "mesh.h5",
         "sim.h5": "results.h5", "results.h5": "sim.h5"}
# something a reader needs but the up-front check does not list: the reader must say so
DEEP = {("build-mesh", "materials.h5"): "rubbers/tread@density_kg_m3",
        "materials.h5": "rubbers/tread/prony_g", "mesh.h5": "sets/tread_nodes",
        "road.h5": "profile/z_m", "sim.h5": "history/rim_angle_rad", "results.h5": "rr/x_m",
        ("report", "results.h5"): "fx_psd/f_hz"}
DAMAGES = ("missing", "truncated", "garbage", "wrong_stage", "missing_dataset", "foreign_version")
CASES = [(stage, art, dmg) for stage, arts in READS.items() for art in arts for dmg in DAMAGES
         if not (stage == "report" and dmg == "missing")  # the report shows what exists
         and not (art.endswith(".json") and dmg not in ("truncated", "garbage"))]


def _digest(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _damage(path: Path, how: str, deep: str) -> None:
    if how == "missing":
        path.unlink()
    elif how == "truncated":  # a copy cut short
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 2])
    elif how == "garbage":
        path.write_bytes(np.random.default_rng(0).bytes(4096))
    elif how == "wrong_stage":
        shutil.copyfile(path.with_name(OTHER[path.name]), path)
    elif how == "missing_dataset":
        with h5py.File(path, "a") as f:
            obj, _, attr = deep.partition("@")
            if attr:
                del f[obj].attrs[attr]
            else:
                del f[obj]
    elif how == "foreign_version":
        with h5py.File(path, "a") as f:
            f.attrs["tirerr_version"] = "9.0.0"
    else:  # pragma: no cover
        raise AssertionError(how)


@pytest.fixture(scope="module")
def finished_run(tiny_chain, tmp_path_factory):
    _cfg, run = tiny_chain
    assert all((run / a).is_file() for a in OTHER), "the tiny chain must have written every artefact"
    return run


@pytest.mark.parametrize("stage,artefact,damage", CASES, ids=[f"{s}-{a}-{d}" for s, a, d in CASES])
def test_damaged_upstream_exits_2_and_changes_nothing(finished_run, tmp_path, stage, artefact, damage):
    from tests.conftest import TINY_SETS

    run = tmp_path / "run"
    shutil.copytree(finished_run, run)
    if stage == "report":
        shutil.rmtree(run / "report", ignore_errors=True)
    deep = DEEP.get((stage, artefact), DEEP.get(artefact, ""))
    _damage(run / artefact, damage, deep)
    before = _digest(run)
    sets = [a for s in TINY_SETS for a in ("--set", s)]
    res = CliRunner().invoke(app, [stage, TINY, "--out", str(run), *sets])
    out = res.output
    assert res.exit_code == 2, out
    assert "Traceback" not in out
    assert isinstance(res.exception, SystemExit), repr(res.exception)
    assert artefact in out, out
    producer = {"materials.h5": "fit-materials", "mesh.h5": "build-mesh", "road.h5": "gen-road",
                "sim.h5": "simulate", "results.h5": "postprocess", "results.json": "postprocess"}[artefact]
    assert f"tirerr {producer}" in out, out  # the command that (re)builds it
    h5 = artefact.endswith(".h5")
    reason = {"missing": "missing", "truncated": "truncated" if h5 else "not valid JSON",
              "garbage": "not an HDF5 file" if h5 else "not valid JSON",
              "wrong_stage": "written by stage", "missing_dataset": deep.split("/")[-1].split("@")[-1],
              "foreign_version": "9.0.0"}[damage]
    assert reason in out, out
    assert _digest(run) == before, "a failed stage changed the run folder"


def test_run_rebuilds_a_damaged_artefact_it_would_have_skipped(tmp_path):
    """`tirerr run` (skip_unchanged) does not trust a damaged artefact whose stamp still matches."""
    from tirerr_cli.config import load_config
    from tirerr_cli.stages import BY_NAME, execute

    cfg = load_config(TINY)
    road = BY_NAME["gen-road"]
    run = tmp_path / "run"
    assert execute(road, cfg, run, skip_unchanged=True)
    with h5py.File(run / "road.h5", "a") as f:  # the stamp survives, the profile does not
        del f["profile/z_m"]
    assert execute(road, cfg, run, skip_unchanged=True) is True
    with h5py.File(run / "road.h5") as f:
        assert "profile/z_m" in f
    assert execute(road, cfg, run, skip_unchanged=True) is False
    (run / "road.h5").write_bytes((run / "road.h5").read_bytes()[:500])  # cut short
    assert execute(road, cfg, run, skip_unchanged=True) is True


@pytest.mark.parametrize("where", ["file", "inside_file"])
def test_out_that_is_not_a_folder_exits_2(tmp_path, where):
    f = tmp_path / "afile"
    f.write_text("keep me\n")
    out = f if where == "file" else f / "run"
    res = CliRunner().invoke(app, ["gen-road", TINY, "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert isinstance(res.exception, SystemExit)
    assert "--out" in res.output and str(f) in res.output.replace("\n", "")
    assert f.read_text() == "keep me\n"


def test_damaged_or_foreign_checkpoint_exits_2(finished_run, tmp_path):
    from tests.conftest import TINY_SETS
    from tirerr_cli.sim import checkpoint

    run = tmp_path / "run"
    shutil.copytree(finished_run, run)
    sets = [a for s in TINY_SETS for a in ("--set", s)]
    ck = run / "sim_checkpoint.npz"
    ck.write_bytes(b"PK\x03\x04 not really a zip")
    before = _digest(run)
    res = CliRunner().invoke(app, ["simulate", TINY, "--out", str(run), "--resume", *sets])
    assert res.exit_code == 2 and isinstance(res.exception, SystemExit), res.output
    assert "sim_checkpoint.npz is damaged" in res.output.replace("\n", "") and "--force" in res.output
    assert _digest(run) == before
    ck.unlink()
    checkpoint.save(ck, {"scal": np.zeros(4)}, {}, {"phase": "roll", "inputs_sha256": "other"})
    before = _digest(run)
    res = CliRunner().invoke(app, ["simulate", TINY, "--out", str(run), "--resume", *sets])
    assert res.exit_code == 2 and isinstance(res.exception, SystemExit), res.output
    assert "other inputs" in res.output and "--force" in res.output
    assert _digest(run) == before
