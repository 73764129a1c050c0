"""build-mesh end to end: CLI, mesh.h5 contract names, mesh.xdmf, mass, user sections, bad
input (exit 2 naming the key), report section (CONTRACT: mesh.h5; PHYSICS §2, §6)."""

import json
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest
from conftest import densities, write_materials
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import ConfigError, load_config
from tirerr_cli.mesh import stage
from tirerr_cli.mesh.schema import MeshCfg
from tirerr_cli.mesh.section import build_section
from tirerr_cli.mesh.size import parse_size
from tirerr_cli.mesh.userfile import write_json

runner = CliRunner()


def _run(run_dir, *sets):
    args = ["build-mesh", str(run_dir / "cfg.yaml"), "--out", str(run_dir)]
    for s in sets:
        args += ["--set", s]
    return runner.invoke(app, args)


def test_cli_writes_contract_datasets(run_dir):
    res = _run(run_dir)
    assert res.exit_code == 0, res.output
    with h5py.File(run_dir / "mesh.h5", "r") as f:
        for k in ("tirerr_version", "stage", "created_utc", "inputs_sha256", "outer_diameter_m",
                  "section_width_m", "mass_kg", "rim_diameter_m", "min_edge_m"):
            assert k in f.attrs, k
        assert "config_yaml" in f
        nodes, hexes = f["nodes_m"][()], f["hex"][()]
        assert nodes.shape[1] == 3 and hexes.shape[1] == 8 and nodes.dtype == np.float64
        assert 2000 <= len(hexes) <= 3000  # the quickstart mesh
        assert f["hex_component"].shape == (len(hexes),)
        assert list(f["hex_component"].attrs["names"]) == ["tread", "sidewall", "apex", "inner_liner", "bead"]
        for layer in ("belt_1", "belt_2", "cap_ply", "carcass"):
            m = f[f"membranes/{layer}"][()]
            assert m.shape[1] == 4 and len(m) > 0 and m.max() < len(nodes)
            assert f[f"membranes/{layer}_direction"].shape == (len(m), 3)
        assert f["sets/inner_faces"].shape[1] == 4
        assert len(f["sets/bead_nodes"]) and len(f["sets/tread_nodes"])
        assert f.attrs["outer_diameter_m"] == pytest.approx(0.7392, abs=1e-3)
        assert f.attrs["min_edge_m"] >= 2.5e-3
        for c in ("tread", "sidewall", "apex", "bead", "carcass", "belt_1"):
            assert f.attrs[f"mass_{c}_kg"] > 0
    assert (run_dir / "mesh.xdmf").is_file()


def test_tread_void_ratio_takes_the_grooves_out_of_the_tread():
    """The smeared pattern: the tread component's density scales by 1 - void x (tread_mm - 2) /
    tread_mm, the other components keep theirs, and the default pattern (void 0.30) brings the
    235/60 R18 into the 10-13 kg of real tyres (PHYSICS §6)."""
    from tirerr_cli.mesh.schema import smeared_void_fraction

    cfg = load_config_default()
    rub, rein = densities()
    cfg.tyre.mesh.construction.tread_void_ratio = 0.0
    solid = stage.build(cfg, rub, rein)
    cfg.tyre.mesh.construction.tread_void_ratio = 0.3
    grooved = stage.build(cfg, rub, rein)
    f = smeared_void_fraction(0.3, cfg.tyre.mesh.construction.tread_mm)
    assert f == pytest.approx(0.3 * 8 / 10)
    t0, t1 = solid["components"]["tread"], grooved["components"]["tread"]
    assert t1["density_kg_m3"] == pytest.approx(t0["density_kg_m3"] * (1 - f), rel=1e-12)
    assert t1["mass_kg"] == pytest.approx(t0["mass_kg"] * (1 - f), rel=1e-12)
    for name in ("sidewall", "apex", "inner_liner", "bead"):
        assert grooved["components"][name]["mass_kg"] == pytest.approx(solid["components"][name]["mass_kg"])
    # the whole tyre loses the grooves' rubber and nothing else
    assert solid["mass_kg"] - grooved["mass_kg"] == pytest.approx(t0["mass_kg"] - t1["mass_kg"], rel=1e-9)


def test_mass_plausible_and_mesh_independent():
    """235/60 R18: 10-13 kg for the real tyre (PHYSICS §6); the slick model (tread_void_ratio 0)
    is allowed up to 16 kg. The mass must not depend on the mesh density beyond a few %."""
    cfg = load_config_default()
    rub, rein = densities()
    coarse = stage.build(cfg, rub, rein)
    cfg.tyre.mesh = MeshCfg(circumferential_elements=96, tread_layers=2, sidewall_layers=2, target_size_mm=6, min_layer_mm=0)
    fine = stage.build(cfg, rub, rein)
    assert 10.0 < coarse["mass_kg"] < 16.0
    assert fine["mass_kg"] == pytest.approx(coarse["mass_kg"], rel=0.03)
    parts = sum(v["mass_kg"] for v in fine["components"].values()) + sum(v["mass_kg"] for v in fine["membranes"].values())
    assert parts == pytest.approx(fine["mass_kg"])


def load_config_default():
    from tirerr_cli.config import validate

    return validate({"name": "t"})


def test_xdmf_parses_and_points_into_mesh_h5(run_dir):
    assert _run(run_dir).exit_code == 0
    root = ET.parse(run_dir / "mesh.xdmf").getroot()
    grids = root.findall(".//Grid")
    assert {g.get("Name") for g in grids} == {"tyre", "cords"}
    items = root.findall(".//DataItem")
    assert items
    with h5py.File(run_dir / "mesh.h5", "r") as f:
        for it in items:
            assert it.get("Format") == "HDF"
            fname, path = it.text.strip().split(":", 1)
            assert (run_dir / fname).is_file()
            assert path in f, path
            dims = tuple(int(d) for d in it.get("Dimensions").split())
            assert f[path].shape == dims, path
        for g in grids:
            top = g.find("Topology")
            n = int(top.get("NumberOfElements"))
            attrs = {a.get("Name"): a for a in g.findall("Attribute")}
            assert ("component" in attrs) if g.get("Name") == "tyre" else ("layer" in attrs)
            for a in attrs.values():
                assert int(a.find("DataItem").get("Dimensions").split()[0]) == n


def test_bad_size_exits_2(run_dir):
    res = _run(run_dir, "tyre.size=235-60-18")
    assert res.exit_code == 2
    assert "tyre.size" in res.output and "not a tyre size designation" in res.output


def test_too_few_elements_exits_2(run_dir):
    res = _run(run_dir, "tyre.mesh.circumferential_elements=6")
    assert res.exit_code == 2
    assert "tyre.mesh.circumferential_elements" in res.output


def test_construction_checks_exit_2(run_dir):
    res = _run(run_dir, "tyre.mesh.construction.belt_2_width_ratio=1.1")
    assert res.exit_code == 2 and "belt_2_width_ratio" in res.output
    res = _run(run_dir, "tyre.mesh.construction.tread_wing_mm=95")
    assert res.exit_code == 2 and "tyre.mesh.construction.tread_wing_mm" in res.output


def test_missing_rubber_names_the_key(tmp_path):
    write_materials(tmp_path / "materials.h5", drop_rubber="apex")
    (tmp_path / "cfg.yaml").write_text("name: x\n")
    res = _run(tmp_path)
    assert res.exit_code == 2 and "materials.rubbers.apex" in res.output
    assert not (tmp_path / "mesh.h5").exists()


def _user_file(tmp_path, sec, name="section.json"):
    return write_json(sec, tmp_path / name)


def test_user_section_round_trip(run_dir):
    """The generated section written as a user file gives the same mesh."""
    sec = build_section(parse_size("235/60R18"), MeshCfg())
    p = _user_file(run_dir, sec)
    assert _run(run_dir).exit_code == 0
    with h5py.File(run_dir / "mesh.h5", "r") as f:
        ref_nodes, ref_mass = f["nodes_m"][()], f.attrs["mass_kg"]
    res = _run(run_dir, f"tyre.mesh.section_file={p}")
    assert res.exit_code == 0, res.output
    with h5py.File(run_dir / "mesh.h5", "r") as f:
        assert f.attrs["source"] == "section_file"
        assert np.allclose(f["nodes_m"][()], ref_nodes, atol=1e-9)
        # same mass except the bead region: a user bead region is taken as all bundle
        assert f.attrs["mass_kg"] == pytest.approx(ref_mass, rel=0.1)


def test_user_section_npz(run_dir):
    sec = build_section(parse_size("205/55R16"), MeshCfg())
    p = run_dir / "sec.npz"
    np.savez(p, nodes=sec.nodes_mm, quads=sec.quads, component=sec.component, component_names=np.array(sec.names),
             inner_edges=sec.inner_edges, tread_edges=sec.tread_edges, bead_nodes=sec.bead_nodes,
             **{f"cords_{k}": v for k, v in sec.cords.items()})
    res = _run(run_dir, f"tyre.mesh.section_file={p}")
    assert res.exit_code == 0, res.output


def test_user_section_inverted_element_named(run_dir):
    sec = build_section(parse_size("235/60R18"), MeshCfg())
    sec.quads[7] = sec.quads[7][::-1]  # one element clockwise
    p = _user_file(run_dir, sec)
    res = _run(run_dir, f"tyre.mesh.section_file={p}")
    assert res.exit_code == 2
    assert "tyre.mesh.section_file" in res.output and "element 7 is inverted" in res.output


def test_user_section_other_errors(run_dir):
    sec = build_section(parse_size("235/60R18"), MeshCfg())
    d = json.loads(_user_file(run_dir, sec).read_text())
    bad = dict(d, inner_surface=[[0, 5]])
    (run_dir / "b1.json").write_text(json.dumps(bad))
    res = _run(run_dir, f"tyre.mesh.section_file={run_dir / 'b1.json'}")
    assert res.exit_code == 2 and "inner_surface" in res.output
    res = _run(run_dir, f"tyre.mesh.section_file={run_dir / 'nope.json'}")
    assert res.exit_code == 2 and "file not found" in res.output
    res = _run(run_dir, f"tyre.mesh.section_file={run_dir / 'x.msh'}")
    assert res.exit_code == 2 and "tyre.mesh.section_file" in res.output


def test_data_files_and_relative_path(tmp_path):
    write_materials(tmp_path / "materials.h5")
    sec = build_section(parse_size("235/60R18"), MeshCfg())
    write_json(sec, tmp_path / "s.json")
    (tmp_path / "cfg.yaml").write_text("name: x\ntyre:\n  mesh:\n    section_file: s.json\n")
    cfg = load_config(tmp_path / "cfg.yaml")
    assert stage.data_files(cfg) == [tmp_path / "s.json"]


def test_report_section(run_dir):
    from tirerr_cli.mesh import report

    cfg = load_config(run_dir / "cfg.yaml")
    assert report.section(cfg, run_dir, run_dir / "rep") is None
    assert _run(run_dir).exit_code == 0
    (run_dir / "rep").mkdir()
    s = report.section(cfg, run_dir, run_dir / "rep")
    assert len(s.figures) == 2 and all((run_dir / "rep" / png).is_file() for png, _ in s.figures)
    assert "mass (kg)" in s.html and "smallest edge" in s.html


def test_config_error_type():
    with pytest.raises(ConfigError, match="tyre.mesh.construction"):
        from tirerr_cli.config import validate

        validate({"tyre": {"mesh": {"construction": {"apex_height_mm": 5}}}})


def test_merged_sidewall_layers_are_announced(run_dir):
    """Two sidewall layers of 3.5 mm / 2 = 1.75 mm are under min_layer_mm = 2: the section is
    built with one, and the stage says so naming the key (rather than silently)."""
    res = _run(run_dir, "tyre.mesh.sidewall_layers=2", "tyre.mesh.min_layer_mm=2.0",
               "tyre.mesh.target_size_mm=12", "tyre.mesh.circumferential_elements=24")
    assert res.exit_code == 0, res.output
    out = " ".join(res.output.split())  # rich may wrap long lines
    assert "tyre.mesh.sidewall_layers: 2 asked, 1 built" in out, out
    with h5py.File(run_dir / "mesh.h5", "r") as f:
        assert f["section"].attrs["package_layers"] == 1
    res = _run(run_dir, "tyre.mesh.sidewall_layers=2", "tyre.mesh.min_layer_mm=1.0",
               "tyre.mesh.target_size_mm=12", "tyre.mesh.circumferential_elements=24", "name=m2")
    assert res.exit_code == 0, res.output
    assert "asked" not in res.output
    with h5py.File(run_dir / "mesh.h5", "r") as f:
        assert f["section"].attrs["package_layers"] == 2
