"""The steady-rolling start (sim/start.py) on a revolved ring: exact rigid spin where the shape
is a turned circle, footprint nodes at rest on the road, the free-rolling radius from them."""

import numpy as np
import pytest

from tirerr_cli.sim import start


def _ring(n_sec=48, radii=(0.30, 0.35, 0.37)):
    th = 2 * np.pi * np.arange(n_sec) / n_sec
    r = np.asarray(radii)
    x = np.stack([np.sin(th)[:, None] * r, np.broadcast_to([0.0, 0.01, 0.02], (n_sec, len(r))),
                  -np.cos(th)[:, None] * r], axis=2)
    return x.reshape(-1, 3), n_sec, len(r)


def test_tangent_of_a_turned_circle_is_the_rigid_spin():
    x, n, p = _ring()
    t = start.sector_tangent(x, n, p)
    rigid = np.stack([x[:, 2], np.zeros(len(x)), -x[:, 0]], axis=1)  # e_y x x
    np.testing.assert_allclose(t, -rigid, atol=1e-14)  # d(chi)/d(theta) = -e_y x x
    v = start.steady_rolling_velocity(x, np.zeros_like(x), np.zeros(3), 10.0, 10.0 / 0.37, t,
                                      np.arange(p))  # the first sector's nodes as rigid
    np.testing.assert_allclose(v, [10.0, 0, 0] + (10.0 / 0.37) * rigid, atol=1e-12)
    with pytest.raises(ValueError):
        start.sector_tangent(x[:-1], n, p)


def test_footprint_nodes_start_at_rest_and_give_the_free_rolling_radius():
    x, n, p = _ring(n_sec=90)
    R_l = 0.36
    xf = x.copy()
    flat = xf[:, 2] < -R_l
    xf[flat, 2] = -R_l  # the tread flattened on the road z = -R_l
    tread = np.arange(len(x))[np.arange(len(x)) % p == p - 1]
    t = start.sector_tangent(xf, n, p)
    road = np.full(len(tread), -R_l)
    R_e = start.free_rolling_radius(xf, t, tread, road, 0.0)
    touch = tread[xf[tread, 2] <= -R_l + 1e-9]
    # independent: the middle half of the touching nodes, by their travel position
    xs = xf[touch, 0]
    mid = touch[np.abs(xs) <= 0.25 * (xs.max() - xs.min()) + 1e-12]
    assert R_e == pytest.approx(np.mean(t[mid, 0]), rel=1e-12)
    assert R_l < R_e <= 0.37 + 1e-12
    v = 10.0
    vel = start.steady_rolling_velocity(xf, np.zeros_like(xf), np.zeros(3), v, v / R_e, t, np.zeros(0, int))
    # inside the footprint (both sector neighbours on the road too) the nodes move along the road,
    # and they are near rest at its middle
    inner = [i for i in touch if xf[(i + p) % len(xf), 2] <= -R_l + 1e-9 and xf[(i - p) % len(xf), 2] <= -R_l + 1e-9]
    assert len(inner) >= 3
    assert np.all(np.abs(vel[inner, 2]) < 1e-9)
    assert np.all(np.abs(vel[mid, 0]) < 0.02 * v)
    assert start.free_rolling_radius(xf, t, tread, road - 0.1, 0.0) != start.free_rolling_radius(xf, t, tread, road, 0.0)


def test_tangent_on_unequal_sectors_is_exact_for_a_turned_circle():
    """Independent: for a rigidly turned circle d(chi)/d(theta) = -e_y x x at every node, also
    where the sector lengths change (the refined arc's grading); the uniform formula would be
    O(h+ - h-) off there."""
    from tirerr_cli.mesh.sectors import refined_angles

    th = refined_angles(48, 1.65, 0.5, 0.02, growth=1.3)
    r = np.array([0.30, 0.35, 0.37])
    x = np.stack([np.sin(th)[:, None] * r, np.broadcast_to([0.0, 0.01, 0.02], (len(th), 3)),
                  -np.cos(th)[:, None] * r], axis=2).reshape(-1, 3)
    t = start.sector_tangent(x, len(th), 3, th)
    rigid = np.stack([x[:, 2], np.zeros(len(x)), -x[:, 0]], axis=1)
    np.testing.assert_allclose(t, -rigid, atol=1e-13)
    # equal angles through the general weights agree with the equal-sector formula
    x0, n, p = _ring()
    np.testing.assert_allclose(start.sector_tangent(x0, n, p, 2 * np.pi * np.arange(n) / n),
                               start.sector_tangent(x0, n, p), atol=1e-14)
    with pytest.raises(ValueError):
        start.sector_tangent(x, len(th), 3, th[:-1])
    # the sector at the bottom: the base sector there
    assert start.bottom_sector_angle(th) == pytest.approx(2 * np.pi / 48, rel=0.05)
    assert start.bottom_sector_angle(2 * np.pi * np.arange(60) / 60) == pytest.approx(2 * np.pi / 60, rel=1e-12)


def test_a_cleat_outside_the_refined_arc_is_reported(caplog):
    """simulate's check of tyre.mesh.refine_arc against the road (sim/stage.py): the arc's
    travel scales with the run's free-rolling radius over the one it was placed with."""
    import logging
    from types import SimpleNamespace

    from tirerr_cli.sim.stage import SimulationRun

    mesh_attrs = dict(refined_arc=True, refine_arc_centre_travel_m=0.6125, refine_arc_rolling_radius_m=0.36,
                      refine_arc_length_m=0.2, outer_diameter_m=0.74)
    for cleat_start, warned in ((0.60, False), (0.40, True)):
        sr = SimpleNamespace(mesh=SimpleNamespace(attrs=mesh_attrs), meta={},
                             road=SimpleNamespace(attrs=dict(cleat_start_m=cleat_start, cleat_width_m=0.025)))
        caplog.clear()
        with caplog.at_level(logging.WARNING, logger="tirerr"):
            SimulationRun._check_refined_arc(sr, 0.3672)
        assert sr.meta["refine_arc_centre_travel_m"] == pytest.approx(0.6125 * 0.3672 / 0.36, rel=1e-12)
        assert sr.meta["refine_arc_half_length_m"] == pytest.approx(0.1 * 0.3672 / 0.37, rel=1e-12)
        assert ("refine_arc" in caplog.text) == warned


def test_revolved_tangent_reads_the_meshs_sector_angles():
    """simulate's tangent comes from mesh.h5's own layout: on a refined arc the unequal angles
    (the equal-sector formula would be far off there), None for a mesh that is not revolved."""
    from tirerr_cli.mesh.sectors import refined_angles

    th = refined_angles(48, 1.65, 0.5, 0.02)
    r = np.array([0.30, 0.37])
    x = np.stack([np.sin(th)[:, None] * r, np.zeros((len(th), 2)), -np.cos(th)[:, None] * r], axis=2).reshape(-1, 3)
    t = start.revolved_tangent(x, dict(circumferential_elements=len(th), section_nodes=2, sector_angles_rad=th))
    np.testing.assert_allclose(t, -np.stack([x[:, 2], np.zeros(len(x)), -x[:, 0]], axis=1), atol=1e-13)
    assert start.revolved_tangent(x, dict(circumferential_elements=len(th) + 1, section_nodes=2)) is None


def test_free_rolling_radius_with_two_planes_astride_the_footprint():
    """No sector plane at the bottom (two straddle the footprint's middle): R_e from the nodes
    nearest the middle, not NaN (which fell back to the rigid spin on a refined arc)."""
    th = 2 * np.pi * (np.arange(48) + 0.4) / 48  # planes at -0.6 and +0.4 sectors from the bottom
    r = np.array([0.37])
    x = np.stack([np.sin(th)[:, None] * r, np.zeros((48, 1)), -np.cos(th)[:, None] * r], axis=2).reshape(-1, 3)
    R_l = 0.37 * np.cos(0.9 * 2 * np.pi / 48)  # only the two planes next to the bottom touch
    xf = x.copy()
    xf[xf[:, 2] < -R_l, 2] = -R_l
    t = start.sector_tangent(xf, 48, 1)
    tread = np.arange(48)
    touch = tread[xf[:, 2] <= -R_l + 1e-9]
    assert len(touch) == 2
    R_e = start.free_rolling_radius(xf, t, tread, np.full(48, -R_l), 0.0)
    assert R_e == pytest.approx(np.mean(t[touch, 0]), rel=1e-12)
