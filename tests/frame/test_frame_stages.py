"""Stage execution: skip when inputs are unchanged, redo on change or --force, upstream checks."""

from pathlib import Path

import pytest
import yaml

from tirerr_cli.config import ConfigError, load_config
from tirerr_cli.stages import BY_NAME, execute

ROAD = BY_NAME["gen-road"]


def test_run_skips_unchanged_and_redoes_changed(tmp_path):
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({"name": "t", "road": {"profile": "flat", "calc_revolutions": 1}}))
    cfg = load_config(tmp_path / "c.yaml")
    run = tmp_path / "run"
    assert execute(ROAD, cfg, run, skip_unchanged=True) is True
    assert execute(ROAD, cfg, run, skip_unchanged=True) is False
    assert execute(ROAD, cfg, run, skip_unchanged=True, force=True) is True
    cfg2 = load_config(tmp_path / "c.yaml", ["road.seed=5"])
    assert execute(ROAD, cfg2, run, skip_unchanged=True) is True
    # a section the stage does not read leaves its hash alone
    cfg3 = load_config(tmp_path / "c.yaml", ["road.seed=5", "contact.friction=0.5"])
    assert execute(ROAD, cfg3, run, skip_unchanged=True) is False


def test_missing_upstream_is_a_user_error(tmp_path):
    cfg = load_config(Path(__file__).resolve().parents[2] / "configs" / "tiny.yaml")
    with pytest.raises(ConfigError, match="fit-materials"):
        execute(BY_NAME["simulate"], cfg, tmp_path / "empty")
