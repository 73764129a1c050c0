"""Keys added to the config after a study was archived leave every existing config's inputs
hash as it was (config.HASH_NEUTRAL): the committed paper study still names its configs'
answers, so `make paper` on a fresh clone takes all of them from the archive."""

import json
from pathlib import Path

import pytest

from tirerr_cli.config import HASH_NEUTRAL, load_config, section
from tirerr_cli.post import sweep, sweep_archive
from tirerr_cli.stages import expected_inputs_hashes

ROOT = Path(__file__).resolve().parents[2]


def _points(sweep_file: Path):
    sw, base = sweep.load_sweep(sweep_file)
    for a in sweep.grid_points(sw):
        sets = [f"{k}={json.dumps(v)}" for k, v in sweep.point_overrides(sw, a).items()]
        yield sweep.point_id(a), load_config(base, sets)


def test_every_point_of_the_paper_study_has_its_record():
    archive = ROOT / "studies" / "paper"
    missing = [pid for pid, cfg in _points(ROOT / "configs" / "sweeps" / "paper.yaml")
               if not sweep_archive.record_path(archive, pid, expected_inputs_hashes(cfg)["results.h5"]).is_file()]
    assert not missing, f"{len(missing)} of 30 points no longer match their archived inputs: {missing[:3]}"


@pytest.mark.parametrize("key", sorted(HASH_NEUTRAL))
def test_a_neutral_key_enters_the_hash_once_set(key):
    """At its neutral value a key is not in the hashed section; set, it is (the value comes from
    the key's own range: a number for a number, a path for a file)."""
    cfg = load_config(ROOT / "configs" / "quickstart.yaml")
    top = key.split(".")[0]
    assert key.split(".")[-1] not in json.dumps(section(cfg, top))
    setting = {"vehicle.tyre_stiffness_n_per_m": "195500"}.get(key)
    if setting is None:
        pytest.skip(f"no example value for {key}")
    cfg2 = load_config(ROOT / "configs" / "quickstart.yaml", [f"{key}={setting}"])
    assert section(cfg2, top) != section(cfg, top)
