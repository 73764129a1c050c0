"""Every config and sweep file shipped in configs/ validates against the schema (a broken
example is the first thing a newcomer would meet)."""

from pathlib import Path

import pytest

from tirerr_cli.config import load_config
from tirerr_cli.post.sweep import grid_points, load_sweep

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted(p for p in (ROOT / "configs").rglob("*.yaml") if "sweeps" not in p.parts)
SWEEPS = sorted((ROOT / "configs" / "sweeps").glob("*.yaml"))


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: str(p.relative_to(ROOT / "configs")))
def test_shipped_config_validates(path):
    cfg = load_config(path)
    assert cfg.tyre.size


@pytest.mark.parametrize("path", SWEEPS, ids=lambda p: p.name)
def test_shipped_sweep_loads_and_its_base_validates(path):
    sw, base = load_sweep(path)
    assert grid_points(sw)
    load_config(base)
