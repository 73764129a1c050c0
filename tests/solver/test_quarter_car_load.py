"""The quarter car's static load (PHYSICS §5.1): a dead load on the rim (the static load step)
and a chassis that carries more than its own weight, against the closed-form equilibria, with
the energy balance closed."""

import numpy as np
import pytest

from tirerr_cli.solver import Model


def _body_model(**qc):
    m = Model(np.zeros((1, 3)))
    dofs = dict(x="fixed", y="fixed", z="fixed", rx="fixed", ry="fixed", rz="fixed")
    b = m.add_rigid_body([0], ref_point=(0.0, 0.0, 0.0), mass=12.0, inertia=np.eye(3), dofs=dofs)
    m.set_gravity((0.0, 0.0, -9.8))
    m.add_quarter_car(b, **qc)
    m.set_dt(1e-4)
    return m


def test_dead_load_is_carried_whatever_the_travel():
    # chassis held, k = 0: the body's support carries its weight plus the dead load exactly
    m = _body_model(mass=280.0, k=0.0, c=0.0, dead_load=2500.0, fixed=True)
    h = m.run(200, history_every=1, energy_tol=0)
    np.testing.assert_allclose(h["rb_fz"], 2500.0 + 12.0 * 9.8, rtol=1e-12)
    np.testing.assert_allclose(h["susp_force"], 2500.0, rtol=1e-12)


def test_extra_weight_moves_the_chassis_equilibrium():
    """A free chassis of mass m with a constant extra force F0 on it, on spring k and damper c:
    it settles where the spring carries m g + F0 (released from the spring's rest preload m g,
    it falls by F0 / k); ETOTAL stays constant."""
    mass, k, c, F0 = 280.0, 30000.0, 3000.0, 250.0
    m = _body_model(mass=mass, k=k, c=c, preload=mass * 9.8, extra_weight=F0)
    h = m.run(40000, history_every=100, energy_tol=0)  # 4 s: ~12 damped periods of 1.6 Hz
    assert h["susp_force"][-1] == pytest.approx(mass * 9.8 + F0, rel=1e-4)
    dz = h["chassis_z"][-1] - 0.5  # it starts at the default height 0.5 m above the body
    assert dz == pytest.approx(-F0 / k, rel=1e-3)
    e = h["total_j"]
    assert np.max(np.abs(e - e[0])) < 1e-6 * np.max(np.abs(h["external_work_j"]))
    assert h["susp_damper_j"][-1] > 0  # the fall's energy went into the damper
