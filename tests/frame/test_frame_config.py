"""The config loader: extends deep-merge, --set overrides, strict validation, one-line errors."""

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import ConfigError, apply_set, deep_merge, load_config

runner = CliRunner()


def write(p: Path, data) -> Path:
    p.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return p


def test_deep_merge_replaces_values_and_merges_maps():
    base = {"a": {"b": 1, "c": [1, 2]}, "d": 1}
    out = deep_merge(base, {"a": {"c": [3]}, "e": 2})
    assert out == {"a": {"b": 1, "c": [3]}, "d": 1, "e": 2}
    assert base["a"]["c"] == [1, 2]  # inputs untouched


def test_extends_chain_and_relative_paths(tmp_path):
    (tmp_path / "base").mkdir()
    write(tmp_path / "base" / "b.yaml", {"name": "b", "road": {"seed": 7, "profile": "file", "file": "prof.csv"}})
    write(tmp_path / "c.yaml", {"extends": "base/b.yaml", "name": "c", "road": {"spacing_mm": 10}})
    cfg = load_config(tmp_path / "c.yaml")
    assert cfg.name == "c"
    assert cfg.road.seed == 7 and cfg.road.spacing_mm == 10
    # a data path is relative to the file that names it, not to the working directory
    assert Path(cfg.road.file) == (tmp_path / "base" / "prof.csv").resolve()


def test_set_overrides_parse_yaml_values(tmp_path):
    write(tmp_path / "c.yaml", {"name": "c"})
    cfg = load_config(tmp_path / "c.yaml", ["vehicle.speed_kmh=60", "road.band_cycles_per_m=[0.1, 2]"])
    assert cfg.vehicle.speed_kmh == 60.0
    assert cfg.road.band_cycles_per_m == (0.1, 2.0)


def test_set_into_a_value_is_an_error():
    with pytest.raises(ConfigError, match="vehicle.speed_kmh.x"):
        apply_set({"vehicle": {"speed_kmh": 3}}, "vehicle.speed_kmh.x=1")


@pytest.mark.parametrize(
    "data, needle",
    [
        ({"vehicle": {"sped_kmh": 30}}, "vehicle.sped_kmh: unknown key"),
        ({"vehicle": {"speed_kmh": -5}}, "vehicle.speed_kmh"),
        ({"road": {"surface": "moon"}}, "road.surface"),
        ({"tyre": {"size": "big"}}, "tyre.size"),
        ({"road": {"band_cycles_per_m": [2, 1]}}, "band_cycles_per_m"),
        ({"vehicle": {"wheel_load_n": 0}}, "vehicle.wheel_load_n"),
        ({"vehicle": {"wheel_load_n": -3000}}, "vehicle.wheel_load_n"),
        # a chassis that alone weighs more than the load cannot give it
        ({"vehicle": {"wheel_load_n": 3000, "chassis_mass_kg": 320}}, "cannot give this load"),
        ({"vehicle": {"wheel_load_n": 100, "rim_mass_kg": 12}}, "no chassis mass can give it"),
        ({"vehicle": {"chassis_mass_kg": "heavy"}}, "vehicle.chassis_mass_kg"),
    ],
)
def test_bad_values_name_the_key(tmp_path, data, needle):
    write(tmp_path / "c.yaml", data)
    with pytest.raises(ConfigError) as ei:
        load_config(tmp_path / "c.yaml")
    assert needle in str(ei.value)
    assert "\n" not in str(ei.value)


def test_unknown_surface_lists_valid_names(tmp_path):
    write(tmp_path / "c.yaml", {"road": {"surface": "moon"}})
    with pytest.raises(ConfigError) as ei:
        load_config(tmp_path / "c.yaml")
    assert "rough_runway" in str(ei.value) and "iso8608_C" in str(ei.value)


def test_missing_and_unparsable_files(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "nope.yaml")
    write(tmp_path / "bad.yaml", "a: [1, 2\n")
    with pytest.raises(ConfigError, match="bad.yaml"):
        load_config(tmp_path / "bad.yaml")
    write(tmp_path / "c.yaml", {"extends": "missing.yaml"})
    with pytest.raises(ConfigError, match="missing.yaml"):
        load_config(tmp_path / "c.yaml")


def test_extends_cycle(tmp_path):
    write(tmp_path / "a.yaml", {"extends": "b.yaml"})
    write(tmp_path / "b.yaml", {"extends": "a.yaml"})
    with pytest.raises(ConfigError, match="cycle"):
        load_config(tmp_path / "a.yaml")


def test_cli_bad_input_exit_2_one_message_no_traceback(tmp_path):
    write(tmp_path / "c.yaml", {"vehicle": {"speed_kmh": "fast"}})
    res = runner.invoke(app, ["gen-road", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "r")])
    assert res.exit_code == 2
    assert "vehicle.speed_kmh" in res.output
    assert "Traceback" not in res.output
    res = runner.invoke(app, ["gen-road", str(tmp_path / "c.yaml"), "--set", "vehicle.speed_kmh=30", "--set", "bad"])
    assert res.exit_code == 2 and "dotted.key=value" in res.output
