"""The generated cross-section: dimensions, components, cord lines, element counts (PHYSICS §2)."""

import numpy as np
import pytest
from conftest import PAPER

from tirerr_cli.mesh.quality import quad_corner_jacobians, quad_edges
from tirerr_cli.mesh.schema import MeshCfg
from tirerr_cli.mesh.section import build_section
from tirerr_cli.mesh.size import parse_size

SIZES = ["235/60R18", "205/55R16", "265/70R17", "175/65R14"]


def _build(size, **kw):
    return build_section(parse_size(size), MeshCfg(**kw))


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("kw", [{}, PAPER], ids=["quickstart", "paper"])
def test_dimensions_match_designation(size, kw):
    s = parse_size(size)
    sec = _build(size, **kw)
    r, y = sec.nodes_mm.T
    assert abs(2 * r.max() - s.outer_diameter_mm) < 1.0  # D + 2 W AR within 1 mm
    width = y.max() - y.min()
    assert abs(width - s.section_width_mm) / s.section_width_mm < 0.02  # within 2 %
    assert r.min() == pytest.approx(s.rim_diameter_mm / 2, abs=1e-6)  # bead seated on the rim


@pytest.mark.parametrize("size", SIZES)
def test_quads_valid_and_symmetric(size):
    sec = _build(size, **PAPER)
    yr = sec.nodes_mm[:, ::-1]
    assert (quad_corner_jacobians(yr, sec.quads) > 0).all()
    # mirror image of the node cloud is the node cloud (symmetric about y = 0)
    a = np.round(sec.nodes_mm, 6)
    b = np.round(sec.nodes_mm * [1, -1], 6) + 0.0
    assert {tuple(p) for p in a} == {tuple(p) for p in b}


def _turn_up_end_heights(sec, size):
    """Heights above the seat of the carcass chain's free ends (its turn-up ends)."""
    deg = np.bincount(sec.cords["carcass"].ravel(), minlength=len(sec.nodes_mm))
    return sec.nodes_mm[np.flatnonzero(deg == 1), 0] - size.rim_diameter_mm / 2


def test_components_and_cords():
    sec = _build("235/60R18", **PAPER)
    present = {sec.names[k] for k in np.unique(sec.component)}
    assert present == {"tread", "sidewall", "apex", "inner_liner", "bead"}
    assert set(sec.cords) == {"carcass", "belt_1", "belt_2", "cap_ply"}
    half = {k: np.abs(sec.nodes_mm[np.unique(e), 1]).max() for k, e in sec.cords.items()}
    assert half["belt_2"] < half["belt_1"] <= half["cap_ply"]  # belt_2 narrower; cap covers
    # carcass runs bead to bead: its edges form one chain per half plus the turn-ups, i.e.
    # degrees are 1 only at the 4 ends (2 turn-up ends, 0 at the centre -- continuous)
    e = sec.cords["carcass"]
    deg = np.bincount(e.ravel(), minlength=len(sec.nodes_mm))
    assert (deg[deg > 0] <= 2).all() and (deg == 1).sum() == 2
    h = parse_size("235/60R18")
    # the chain's two ends are the turn-up ends, at about turn_up_height above the seat (by
    # default half the section height, 70.5 mm here); an explicit key overrides it
    assert np.allclose(_turn_up_end_heights(sec, h), 0.5 * h.section_height_mm, atol=8.0)
    sec45 = build_section(h, MeshCfg(**PAPER, construction={"turn_up_height_mm": 45.0}))
    assert np.allclose(_turn_up_end_heights(sec45, h), 45.0, atol=8.0)
    # the carcass passes below the bead bundle (it wraps it)
    bead = sec.component == sec.names.index("bead")
    r_bead_min = sec.nodes_mm[sec.quads[bead], 0].min()
    assert sec.nodes_mm[np.unique(e), 0].min() <= r_bead_min + 1e-9


def test_quickstart_is_small_with_large_edges():
    sec = _build("235/60R18")  # config defaults = quickstart
    assert 30 <= len(sec.quads) <= 50
    assert quad_edges(sec.nodes_mm, sec.quads).min() >= 2.5
    assert sec.info["inner_liner_merged"]  # 1.2 mm liner merged (min_layer_mm = 2.5)


def test_paper_mesh_is_fine():
    sec = _build("235/60R18", **PAPER)
    assert len(sec.quads) >= 100
    assert not sec.info["inner_liner_merged"]
    assert quad_edges(sec.nodes_mm, sec.quads).min() == pytest.approx(1.2, abs=0.05)  # the liner


def test_layer_counts_follow_config():
    a = _build("235/60R18", tread_layers=3, sidewall_layers=3, min_layer_mm=0, target_size_mm=8)
    b = _build("235/60R18", tread_layers=1, sidewall_layers=1, min_layer_mm=0, target_size_mm=8)
    assert a.info["package_layers"] == 3 and b.info["package_layers"] == 1
    assert len(a.quads) > len(b.quads)
    # min_layer_mm merges belt-package groups thinner than it
    c = _build("235/60R18", sidewall_layers=3, min_layer_mm=1.0, target_size_mm=8)
    assert c.info["package_layers"] < 3
