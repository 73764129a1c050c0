"""The running rolling-resistance integrals (PHYSICS §5.2): sum |Fx| |dUx| and sum Fx dUx over
every solver step, against an independent integral of a known force signal, and the sampled
history's integral that misses force content above its Nyquist."""

import numpy as np

from tirerr_cli.post import metrics
from tirerr_cli.solver import Amplitude, Model


def _rig(f_hz, amp_n, speed_m_s, t_end, dt):
    """A rigid body moved at a prescribed speed in x while a known force F(t) = A cos(2 pi f t)
    acts on it along x: the rig's reaction is Rx = -F, so sum |Rx| dUx = v int |F| dt."""
    m = Model(np.zeros((1, 3)))
    dofs = dict(x=("velocity", speed_m_s), y="fixed", z="fixed", rx="fixed", ry="fixed", rz="fixed")
    m.add_rigid_body([0], ref_point=(0.0, 0.0, 0.0), mass=2.0, inertia=np.eye(3), dofs=dofs)
    t = np.linspace(0.0, t_end + 10 * dt, 40001)
    a = np.cos(2 * np.pi * f_hz * t)
    m.add_nodal_force([0], (amp_n, 0.0, 0.0), Amplitude.table(t, a))
    m.set_dt(dt)
    return m, t, a


def test_per_step_integrals_match_the_force_signal_and_the_samples_do_not():
    # a 1 kHz force sampled by the history every 1e-3 s: every sample falls on a crest, as the
    # tread's element-passing force can fold onto the history interval
    f_hz, A, v, dt = 1000.0, 100.0, 20.0, 1e-5
    n = 20000
    m, t_tab, a_tab = _rig(f_hz, A, v, n * dt, dt)
    h = m.run(n, history_every=100, energy_tol=0)
    t, x = h["time_s"], h["rb_x"]
    fx = h["rb_fx"]
    np.testing.assert_allclose(fx, -A * np.interp(t, t_tab, a_tab), atol=1e-9 * A)
    # independent: v times the integral of |F| and of -F between the first and last history
    # rows, on a grid 200x finer than the solver step
    tt = np.linspace(t[0], t[-1], 200 * n + 1)
    ff = A * np.interp(tt, t_tab, a_tab)
    abs_ref = v * np.trapezoid(np.abs(ff), tt)
    sgn_ref = v * np.trapezoid(-ff, tt)
    e_abs = h["rr_abs_work_j"][-1] - h["rr_abs_work_j"][0]
    e_sgn = h["rr_signed_work_j"][-1] - h["rr_signed_work_j"][0]
    assert abs(e_abs / abs_ref - 1) < 2e-3, (e_abs, abs_ref)
    assert abs(e_sgn - sgn_ref) < 2e-3 * abs_ref
    # the trapezoid of the sampled history folds the 930 Hz force: far off the true value
    e_samp = metrics.energy_abs_fx(x - x[0], fx)[-1]
    assert abs(e_samp / abs_ref - 1) > 0.3, (e_samp, abs_ref)


def test_effective_rr_uses_the_running_integrals():
    """effective_rr takes the running integrals when given: a made-up cumulative energy that no
    force sample could give comes back as RR."""
    x = np.linspace(0.0, 10.0, 1001)
    fx = np.zeros_like(x)
    ang = x / 0.35
    e_abs = 7.0 * x   # 7 N everywhere
    w = -2.0 * x
    eff = metrics.effective_rr(x, fx, ang, 1.0, 3, abs_work_j=e_abs, signed_work_j=w)
    np.testing.assert_allclose(eff["rr_per_revolution_n"], [7.0, 7.0, 7.0], rtol=1e-9)
    assert abs(eff["rr_signed_mean_n"] + 2.0) < 1e-9
    eff0 = metrics.effective_rr(x, fx, ang, 1.0, 3)
    assert eff0["rr_effective_n"] == 0.0
