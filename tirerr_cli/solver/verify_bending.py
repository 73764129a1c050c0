"""Verification of bending in one element layer (the physical hourglass form, hourglass.py):
its stiffness against Timoshenko beam theory, and its loss per cycle against a refined mesh
and the linear-viscoelastic value 2 pi tan(delta) x the peak stored energy.

Registered in verify_common.CASES (verify.py imports this module at its end).
"""

from __future__ import annotations

import math

import numpy as np

from .meshes import box_mesh, select
from .model import Amplitude, Model
from .verify_common import _cantilever, _row, case, rubber

# --------------------------------------------------------------------- one-layer stiffness
ASPECTS = (1, 2, 4)  # element length / thickness of the one-layer cantilevers


@case("physical_hourglass_bending")
def case_physical_bending():
    """Cantilever L/h = 12 of one element through the thickness with the physical hourglass
    form (no kappa), elements of aspect ratio 1, 2 and 4 (12, 6 and 3 along), bulk/shear 20:
    tip deflection against Timoshenko PL^3/3EI + PL/(k G A); each within 10 %. Beside it the
    Flanagan-Belytschko form at kappa 0.1 on the aspect-1 mesh (8.6x: its bending is kappa's)."""
    res = []
    for r in ASPECTS:
        d, ref, _ae = _cantilever(1, nl=12 // r, form="physical", Lb=0.12, bulk_to_shear=20.0)
        res.append(d / ref)
    fb, ref_fb, _ = _cantilever(1, kappa=0.1, nl=12, Lb=0.12, bulk_to_shear=20.0)
    err = max(abs(x - 1.0) for x in res)
    return _row("physical_hourglass_bending", "Timoshenko PL^3/3EI + PL/(kGA)",
                "delta/ref = " + ", ".join(f"{x:.4f}" for x in res)
                + f" (aspect {', '.join(map(str, ASPECTS))}; one layer)", "1", err, 0.10,
                note=f"Flanagan-Belytschko kappa 0.1, one layer, aspect 1: delta/ref = {fb / ref_fb:.2f}")


# --------------------------------------------------------------------- one-layer loss
PRONY_G = (0.25, 0.25)
PRONY_TAU = (1.0e-3, 5.0e-3)   # tan(delta) 0.2-0.25 over 20-100 Hz; steady after ~25 ms
FREQS_HZ = (20.0, 100.0)


def complex_moduli(mu0, K, g, tau, omega):
    """G*(omega) of the Prony series and E* = 9 K G* / (3 K + G*) (K elastic)."""
    g = np.asarray(g, float)
    tau = np.asarray(tau, float)
    iwt = 1j * omega * tau
    G = mu0 * ((1.0 - g.sum()) + np.sum(g * iwt / (1.0 + iwt)))
    return G, 9.0 * K * G / (3.0 * K + G)


def _strip_cycle(nt, nl, f_hz, form="physical", amp_m=2e-5, bulk_to_shear=20.0):
    """A cantilever strip 40 x 5 x 5 mm (nt layers, nl along) of Prony rubber whose tip is
    moved by u = amp (1 - cos w t) / 2; returns (loss over the last cycle [J], the LVE loss of
    that cycle [J], the LVE peak stored energy [J]). Density 1.1 kg/m^3 (a thousandth of
    rubber's) keeps the first bending mode near 800 Hz, so the strip bends quasi-statically
    at 100 Hz (inertia changes the loss by ~(f/f1)^2 ~ 2 %); bulk/shear 20 as the tyre's
    compounds (the hourglass stiffness relaxes as mu does: exact for incompressible rubber,
    within ~2 % at 20; at bulk/shear 3 the one-layer loss came out 4-9 % high)."""
    Lb, b, h = 0.04, 0.005, 0.005
    X, conn = box_mesh(nl, 1, nt, Lb, b, h)
    mat = rubber(C20=0.0, C30=0.0, bulk_to_shear=bulk_to_shear, bulk_q1=0.0, bulk_q2=0.0, density=1.1,
                 prony_g=PRONY_G, prony_tau=PRONY_TAU, hourglass=0.1, hourglass_form=form)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    m.fix(select(X, 0, 0), "xyz")
    tip = select(X, 0, Lb)
    w = 2 * math.pi * f_hz
    period = 1.0 / f_hz
    n_cyc = max(2, int(math.ceil(0.03 / period)) + 1)   # > 5 tau_max before the measured cycle
    t = np.linspace(0.0, n_cyc * period, 200 * n_cyc + 1)
    m.prescribe_velocity(tip, "z", 0.5 * amp_m * w, Amplitude.table(t, np.sin(w * t)))
    m.set_dt(None)
    steps_cycle = int(round(period / m.dt))
    m.set_dt(period / steps_cycle)                       # whole steps per cycle
    m.run((n_cyc - 1) * steps_cycle, history_every=steps_cycle, energy_tol=0.0)
    vd0 = m.energies()["viscous_j"]
    m.run(steps_cycle, history_every=steps_cycle, energy_tol=0.0)
    loss = m.energies()["viscous_j"] - vd0
    # linear viscoelastic Timoshenko cantilever under a prescribed tip displacement x0
    G, E = complex_moduli(mat.mu0, mat.K0, PRONY_G, PRONY_TAU, w)
    nu = (3 * mat.K0 - 2 * mat.mu0) / (2 * (3 * mat.K0 + mat.mu0))
    I_ = b * h ** 3 / 12
    ks = 10 * (1 + nu) / (12 + 11 * nu)
    k_star = 1.0 / (Lb ** 3 / (3 * E * I_) + Lb / (ks * G * b * h))
    x0 = 0.5 * amp_m
    return loss, math.pi * k_star.imag * x0 ** 2, 0.5 * k_star.real * x0 ** 2


@case("bending_dissipation")
def case_bending_dissipation():
    """A strip of one element layer of Prony rubber (physical hourglass form) bent to and fro
    at 20 and 100 Hz: loss per cycle within 5 % of a 4-layer mesh and of the linear
    viscoelastic value 2 pi tan(delta) U_peak (Timoshenko cantilever, E* and G* of the Prony
    series). Beside it the Flanagan-Belytschko form, whose one-layer bending stores without loss."""
    parts, errs = [], []
    for f in FREQS_HZ:
        one, lve, u_pk = _strip_cycle(1, 8, f)
        fine, _, _ = _strip_cycle(4, 16, f)
        fb, _, _ = _strip_cycle(1, 8, f, form="stiffness")
        e1, e2 = abs(one / fine - 1.0), abs(one / lve - 1.0)
        errs.append(max(e1, e2))
        tan_d = lve / (2 * math.pi * u_pk)
        parts.append(f"{f:g} Hz: 1 layer {one * 1e9:.4g} nJ, 4 layers {fine * 1e9:.4g} nJ, LVE "
                     f"{lve * 1e9:.4g} nJ (tan d {tan_d:.3f}); FB 1 layer {fb * 1e9:.3g} nJ")
    return _row("bending_dissipation", "2 pi tan(delta) U_peak; 4-layer mesh",
                "; ".join(parts), "per cycle", max(errs), 0.05,
                note="error = worst of |1 layer / 4 layers - 1| and |1 layer / LVE - 1|")
