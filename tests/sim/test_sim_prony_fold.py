"""The tyre's Prony folding (simulation.prony_fold_factor, sim/tyre.py): which terms a run folds
and where it says so (the kernels' side: tests/solver/test_prony_fold.py)."""

import json

import numpy as np
import pytest


def test_the_tyre_folds_only_terms_beyond_the_factor(tiny_chain):
    """The factory folds the terms with tau > factor x the run's simulated time, and the
    simulate stage records them (sim.h5 meta prony_folded, prony_window_s)."""
    import h5py

    from tirerr_cli.sim.inputs import load_materials, load_mesh, load_road
    from tirerr_cli.sim.tyre import PhaseSpec, TyreModelFactory, simulated_time_s

    cfg, run = tiny_chain
    mesh, mats, road = load_mesh(run / "mesh.h5"), load_materials(run / "materials.h5"), load_road(run / "road.h5")
    fac = TyreModelFactory(cfg, mesh, mats, road)
    assert fac.folded_terms() == {}                      # no window: nothing folded
    T = simulated_time_s(cfg, road)
    fac.prony_window_s = T
    folded = fac.folded_terms()
    f = cfg.simulation.prony_fold_factor
    for name, r in mats.rubbers.items():
        expect = [float(t) for t in r.prony_tau_s if t > f * T]
        assert folded.get(name, []) == expect
    assert any(folded.values())                           # the tiny run folds its long terms
    with h5py.File(run / "sim.h5") as h:
        meta = json.loads(h.attrs["meta_json"])
    assert meta["prony_window_s"] == pytest.approx(T)
    assert meta["prony_folded"] == folded
    # a folded model's branches: the tread keeps its other terms, in their order, and the
    # folded g leaves the branches' sum (so joins the elastic part 1 - sum g)
    m = fac.build(PhaseSpec("roll", None, "rolling", True), 0.0)
    tread = mats.rubbers["tread"]
    keep = np.asarray(tread.prony_tau_s) <= f * T
    mat = m.materials[fac.material_components.index("tread")]
    np.testing.assert_array_equal(np.asarray(mat.prony_tau), np.asarray(tread.prony_tau_s)[keep])
    np.testing.assert_array_equal(np.asarray(mat.prony_g), np.asarray(tread.prony_g)[keep])
    assert float(np.sum(mat.prony_g)) < float(np.sum(tread.prony_g))
