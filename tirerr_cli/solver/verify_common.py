"""What the verification modules share: the case registry, the row a case returns, the test
rubber, and two helpers (the bending cantilever, zero crossings).

Below verify.py and its case modules (verify_bending, verify_contact, verify_rig), so that the
imports run one way: each case module registers into CASES from here, and verify.py imports
the case modules to fill the registry.
"""

from __future__ import annotations

import math

import numpy as np

from .meshes import box_mesh, select
from .model import Amplitude, Material, Model

CASES = {}


def case(name):
    def deco(f):
        CASES[name] = f
        return f
    return deco


def _row(name, ref, computed, refval, err, tol, note="", ok=None):
    ok = (err <= tol) if ok is None else ok
    return {"case": name, "reference": ref, "computed": computed, "reference_value": refval,
                "error": float(err), "tolerance": float(tol), "status": "PASS" if ok else "FAIL",
                "note": note}


def rubber(**kw):
    p = {"density": 1100.0, "C10": 0.5e6, "C20": -0.02e6, "C30": 0.003e6, "bulk_to_shear": 20.0,
             "hourglass": 0.1}
    p.update(kw)
    return Material(**p)


def _zero_crossings(t, u):
    s = np.sign(u)
    k = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    return t[k] - u[k] * (t[k + 1] - t[k]) / (u[k + 1] - u[k])


def _cantilever(nt, kappa=0.1, nl=None, form="stiffness", Lb=0.1, bulk_to_shear=3.0):
    h, b = 0.01, 0.01
    nl = 10 * nt if nl is None else nl
    X, conn = box_mesh(nl, 1, nt, Lb, b, h)
    mat = rubber(C20=0.0, C30=0.0, bulk_to_shear=bulk_to_shear, hourglass=kappa, bulk_q1=0.0,
                 bulk_q2=0.0, hourglass_form=form)
    mu, K = mat.mu0, mat.K0
    E = 9 * K * mu / (3 * K + mu)
    nu = (3 * K - 2 * mu) / (2 * (3 * K + mu))
    G = mu
    I = b * h ** 3 / 12
    A = b * h
    ks = 10 * (1 + nu) / (12 + 11 * nu)
    P = 1e-3
    delta_ref = P * Lb ** 3 / (3 * E * I) + P * Lb / (ks * G * A)
    w1 = 1.875 ** 2 * math.sqrt(E * I / (mat.density * A * Lb ** 4))
    mat.alpha = 1.2 * w1
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    m.fix(select(X, 0, 0), "xyz")
    tipn = select(X, 0, Lb)
    T1 = 2 * math.pi / w1
    m.add_nodal_force(tipn, (0, 0, -P / len(tipn)), Amplitude.smooth_ramp(1.5 * T1))
    m.set_dt(None)
    nsteps = int(6 * T1 / m.dt)
    m.run(nsteps, history_every=max(nsteps // 50, 1))
    delta = -np.mean(m.positions[tipn, 2] - X[tipn, 2])
    en = m.energies()
    return delta, delta_ref, en["artificial_j"] / en["internal_j"]
