"""Revolved 3D mesh: positive corner Jacobians, Pappus volume with its O(1/n^2) chord error,
node/face sets on the right surfaces, cord directions (PHYSICS §2)."""

import numpy as np
import pytest
from conftest import PAPER

from tirerr_cli.mesh.quality import hex_corner_jacobians, hex_volumes, quad_areas
from tirerr_cli.mesh.revolve import revolve
from tirerr_cli.mesh.schema import MeshCfg
from tirerr_cli.mesh.section import build_section
from tirerr_cli.mesh.size import parse_size

SIZES = ["235/60R18", "205/55R16", "265/70R17", "175/65R14"]
ANGLES = dict(belt_1=24.0, belt_2=-24.0, cap_ply=0.0, carcass=90.0)


def _sec(size="235/60R18", **kw):
    return build_section(parse_size(size), MeshCfg(**kw))


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("kw", [{}, PAPER], ids=["quickstart", "paper"])
def test_all_corner_jacobians_positive(size, kw):
    sec = _sec(size, **kw)
    m = revolve(sec, 48, ANGLES)
    jac = hex_corner_jacobians(m.nodes_m, m.hex)  # the 8 corners of every hexahedron
    assert jac.shape == (len(sec.quads) * 48, 8)
    assert (jac > 0).all()


def _pappus(sec):
    """Section area times 2 pi times its centroid radius (m^3), from the quads (shoelace)."""
    yr = sec.nodes_mm[:, ::-1] * 1e-3
    a = quad_areas(yr, sec.quads)
    X = yr[sec.quads]
    # centroid radius of each straight-edged quad: split in two triangles
    def tri(p, q, s):
        ar = 0.5 * ((q[:, 0] - p[:, 0]) * (s[:, 1] - p[:, 1]) - (s[:, 0] - p[:, 0]) * (q[:, 1] - p[:, 1]))
        return ar, (p[:, 1] + q[:, 1] + s[:, 1]) / 3
    a1, r1 = tri(X[:, 0], X[:, 1], X[:, 2])
    a2, r2 = tri(X[:, 0], X[:, 2], X[:, 3])
    assert np.allclose(a1 + a2, a)
    return 2 * np.pi * float(np.sum(a1 * r1 + a2 * r2))


def test_pappus_volume_and_second_order_convergence():
    """Pappus: V = A * 2 pi * r_c. The chord-sided sectors give exactly V sin(dt)/dt, so the
    relative error is ~ dt^2/6 = O(1/n^2): halving the sector angle quarters it."""
    sec = _sec(**PAPER)
    v_ref = _pappus(sec)
    errs = []
    ns = [24, 48, 96, 192]
    for n in ns:
        m = revolve(sec, n)
        v = hex_volumes(m.nodes_m, m.hex).sum()
        errs.append(abs(v - v_ref) / v_ref)
        dt = 2 * np.pi / n
        assert v / v_ref == pytest.approx(np.sin(dt) / dt, rel=1e-9)
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.allclose(rates, 2.0, atol=0.02), rates
    assert errs[1] == pytest.approx((2 * np.pi / 48) ** 2 / 6, rel=0.01)  # 48 sectors: 0.29 % low


def test_sets_on_the_right_surfaces():
    size = parse_size("235/60R18")
    sec = _sec(**PAPER)
    m = revolve(sec, 60, ANGLES)
    r = np.hypot(m.nodes_m[:, 0], m.nodes_m[:, 2]) * 1e3
    y = m.nodes_m[:, 1] * 1e3
    r_rim = size.rim_diameter_mm / 2
    # bead nodes: on the seat (r = rim radius) or on the flange face (|y| = rim half-width, low)
    b = m.bead_nodes
    on_seat = np.isclose(r[b], r_rim, atol=1e-6)
    on_flange = np.isclose(np.abs(y[b]), size.rim_width_mm / 2, atol=0.05) & (r[b] <= r_rim + 12.0 + 1e-6)
    assert len(b) and (on_seat | on_flange).all() and on_seat.any() and on_flange.any()
    # tread nodes: the outer radius is on the tread; all tread nodes are on the outer crown/shoulder
    t = m.tread_nodes
    assert r[t].max() == pytest.approx(size.outer_diameter_mm / 2, abs=1e-6)
    assert r.max() == r[t].max()
    assert r[t].min() > r_rim + 0.6 * size.section_height_mm
    # inner faces: none touches the outer surface, and the right-hand normal points into the
    # material, i.e. away from the cavity: at the crown that is radially outward
    f = m.inner_faces
    X = m.nodes_m[f]
    n = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
    c = X.mean(axis=1)
    rad = c * [1, 0, 1] / np.linalg.norm(c * [1, 0, 1], axis=1, keepdims=True)
    crown = np.abs(c[:, 1]) < 0.05
    assert (np.einsum("ij,ij->i", n[crown], rad[crown]) > 0).all()
    side = c[:, 1] > 0.1  # +y sidewall: into the material is +y
    assert (n[side, 1] > 0).all()
    assert not np.isin(f, t).any()
    # tread faces point out of the material: radially outward at the crown
    X = m.nodes_m[m.tread_faces]
    n = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
    c = X.mean(axis=1)
    assert (np.einsum("ij,ij->i", n, c * [1, 0, 1]) > 0).all()


def test_cord_directions():
    sec = _sec(**PAPER)
    m = revolve(sec, 60, ANGLES)
    for layer, d in m.directions.items():
        assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
        X = m.nodes_m[m.membranes[layer]]
        c = X.mean(axis=1)
        e_th = np.stack([-c[:, 2], np.zeros(len(c)), c[:, 0]], 1)  # d/dtheta of (r sin, y, -r cos)
        e_th /= np.linalg.norm(e_th, axis=1, keepdims=True)
        nrm = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
        assert np.abs(np.einsum("ij,ij->i", d, nrm)).max() < 1e-9 * np.abs(nrm).max() + 1e-12  # in the tangent plane
        cosang = np.einsum("ij,ij->i", d, e_th)
        assert np.allclose(np.abs(cosang), abs(np.cos(np.deg2rad(ANGLES[layer]))), atol=1e-3), layer
    # crossed belts: the axial components have opposite signs
    assert np.sign(m.directions["belt_1"][:, 1]).mean() == 1.0
    assert np.sign(m.directions["belt_2"][:, 1]).mean() == -1.0
    # membranes sit on hexahedron nodes
    assert np.isin(np.concatenate([v.ravel() for v in m.membranes.values()]), m.hex).all()
