"""A refined arc of the circumference (mesh/sectors.py, issue 18): the arc's elements, the
grading between them and the base sectors, the revolved mesh's volume on unequal sectors
against Pappus with each sector's own chord factor, positive Jacobians, and the mesh stage's
placement of the arc and its bad input."""

import h5py
import numpy as np
import pytest
from conftest import PAPER

from tirerr_cli.mesh.quality import hex_corner_jacobians, hex_volumes
from tirerr_cli.mesh.revolve import revolve
from tirerr_cli.mesh.schema import MeshCfg
from tirerr_cli.mesh.section import build_section
from tirerr_cli.mesh.sectors import equal_angles, refined_angles
from tirerr_cli.mesh.size import parse_size


def _lengths(th):
    return np.mod(np.roll(th, -1) - th, 2 * np.pi)


@pytest.mark.parametrize("centre", [0.0, 1e-17, 0.3, 1.65, 2 * np.pi - 0.05, 2 * np.pi + 1.0])
def test_refined_arc_lengths_grading_and_place(centre):
    n, arc, h = 48, 0.5, 0.01
    th = refined_angles(n, centre, arc, h, growth=1.3)
    assert np.all(np.diff(th) > 0) and th[0] >= 0 and th[-1] < 2 * np.pi
    L = _lengths(th)
    assert L.sum() == pytest.approx(2 * np.pi, rel=1e-12)
    fine = np.isclose(L, h, rtol=1e-9)
    assert fine.sum() == 50  # ceil(0.5 / 0.01)
    # the fine elements are consecutive and centred on `centre`
    k = np.flatnonzero(fine)
    start = th[k[0]] if np.all(np.diff(k) == 1) else th[k[np.argmax(np.diff(k)) + 1]]
    mid = np.mod(start + 0.5 * fine.sum() * h, 2 * np.pi)
    assert abs(np.angle(np.exp(1j * (mid - centre)))) < 1e-9
    # neighbours within the growth ratio (the last graded one against the base: within 1.3 too,
    # up to the base sectors' rounding to a whole number)
    ratio = np.maximum(L / np.roll(L, 1), np.roll(L, 1) / L)
    assert ratio.max() <= 1.3 * (1 + 1.0 / 40) + 1e-9
    assert L.max() == pytest.approx(2 * np.pi / n, rel=0.05)


@pytest.mark.parametrize("centre", [1.0, 1.65, 3.0, 5.0])
def test_a_plane_on_the_bottom_where_the_base_sectors_cover_it(centre):
    """The standing tyre's footprint centred on a sector plane, as on equal sectors (else two
    planes straddle it and the footprint is lopsided), whatever the arc's place."""
    th = refined_angles(48, centre, 0.5, 0.01, growth=1.3)
    assert th[0] == 0.0
    L = _lengths(th)
    base = 2 * np.pi / 48
    # the two base runs either side of the bottom, each rounded to whole sectors
    assert 0.75 * base <= min(L[0], L[-1]) and max(L[0], L[-1]) <= 4 / 3 * base
    assert L.sum() == pytest.approx(2 * np.pi, rel=1e-12)


def test_centre_zero_and_fine_pairs_that_round_to_two_pi():
    """A plane that should fall on theta = 0 may come out a rounding below it; mod 2 pi then
    gives 2 pi itself, which no sector plane may have (found by review: about 6 % of element /
    length pairs at centre 0 failed, 4 mm x 200 mm among them)."""
    R = 0.3696
    for e_mm in (2, 4, 6, 8, 15):
        for l_mm in (100, 200, 250, 300):
            th = refined_angles(48, 0.0, l_mm * 1e-3 / R, e_mm * 1e-3 / R)
            assert th[0] >= 0 and th[-1] < 2 * np.pi and np.all(np.diff(th) > 0)


def test_refined_arc_bad_input():
    with pytest.raises(ValueError, match="shorter than the base"):
        refined_angles(48, 0.0, 0.5, 0.2)
    with pytest.raises(ValueError, match="no room"):
        refined_angles(12, 0.0, 6.0, 0.01)


def test_unequal_sectors_volume_is_pappus_with_each_sectors_chord_factor():
    """Independent: Pappus V = A 2 pi r_c, and a chord-sided sector of angle d holds
    sin(d)/d of its revolved volume, so V_mesh = V sum_k sin(d_k) / (2 pi)."""
    sec = build_section(parse_size("235/60R18"), MeshCfg(**PAPER))
    v_eq = hex_volumes(*_mesh(sec, equal_angles(400))).sum()
    th = refined_angles(48, 1.65, 0.6, 0.015)
    v = hex_volumes(*_mesh(sec, th)).sum()
    d = _lengths(th)
    # the 400-sector mesh is 1 - 4e-5 of Pappus; reference the ratio through it
    pappus = v_eq / (400 * np.sin(2 * np.pi / 400) / (2 * np.pi))
    assert v == pytest.approx(pappus * np.sum(np.sin(d)) / (2 * np.pi), rel=1e-9)
    m = revolve(sec, 0, None, th)
    assert (hex_corner_jacobians(m.nodes_m, m.hex) > 0).all()
    assert m.n_sectors == len(th) and np.array_equal(m.theta_rad, th)
    # equal sectors by angle are bit for bit the equal-sector mesh
    a, b = revolve(sec, 48), revolve(sec, 0, None, equal_angles(48))
    assert np.array_equal(a.nodes_m, b.nodes_m) and np.array_equal(a.hex, b.hex)


def _mesh(sec, th):
    m = revolve(sec, 0, None, th)
    return m.nodes_m, m.hex


def test_revolve_rejects_unsorted_angles():
    sec = build_section(parse_size("235/60R18"), MeshCfg())
    with pytest.raises(ValueError, match="increase"):
        revolve(sec, 0, None, np.array([0.0, 2.0, 1.0, 3.0]))


def test_mesh_stage_places_the_arc_and_checks_its_keys(run_dir):
    from test_mesh_stage import _run

    res = _run(run_dir, "tyre.mesh.circumferential_elements=48",
               "tyre.mesh.refine_arc={centre_travel_m: 0.6125, length_mm: 200, element_mm: 8}")
    assert res.exit_code == 0, res.output
    with h5py.File(run_dir / "mesh.h5") as f:
        th = f["sector_angles_rad"][()]
        a = f.attrs
        R_o = 0.5 * a["outer_diameter_m"]
        assert a["circumferential_elements"] == len(th) == len(f["nodes_m"]) // a["section_nodes"]
        assert a["base_circumferential_elements"] == 48 and bool(a["refined_arc"])
        # placed at travel / (0.98 R_o) ahead of the bottom
        assert a["refine_arc_centre_rad"] == pytest.approx(0.6125 / (0.98 * R_o), rel=1e-12)
        assert a["refine_arc_rolling_radius_m"] == pytest.approx(0.98 * R_o, rel=1e-12)
        L = _lengths(th) * R_o
        fine = np.flatnonzero(np.isclose(L, 8e-3, rtol=1e-9))
        assert len(fine) == 25 and np.all(np.diff(fine) == 1)
        # the fine elements themselves are where the record says: their middle at the centre
        mid = th[fine[0]] + 0.5 * 25 * 8e-3 / R_o
        assert mid == pytest.approx(a["refine_arc_centre_rad"], abs=1e-9)
        # the sector planes are where the nodes are
        x = f["nodes_m"][()].reshape(len(th), -1, 3)
        assert np.allclose(np.mod(np.arctan2(x[:, -1, 0], -x[:, -1, 2]), 2 * np.pi), th, atol=1e-12)
    res = _run(run_dir, "tyre.mesh.circumferential_elements=48",
               "tyre.mesh.refine_arc={centre_travel_m: 0.6, element_mm: 60}")
    assert res.exit_code == 2 and "tyre.mesh.refine_arc.element_mm" in res.output and "base sector" in res.output
    res = _run(run_dir, "tyre.mesh.refine_arc={centre_travel_m: 0.6, element_mm: 8, length_mm: 1500}")
    assert res.exit_code == 2 and "tyre.mesh.refine_arc.length_mm" in res.output
    res = _run(run_dir, "tyre.mesh.circumferential_elements=48",
               "tyre.mesh.refine_arc={centre_travel_m: 0, length_mm: 100, element_mm: 2}")
    assert res.exit_code == 0, res.output
    res = _run(run_dir, "tyre.mesh.refine_arc={element_mm: 8}")
    assert res.exit_code == 2 and "centre_travel_m" in res.output
