"""The wheel load (PHYSICS §5.1): chassis mass derived from the load minus the weight of rim
and tyre, or a chassis mass by hand with the rest of the load resting on it; a load that the
tyre and rim alone outweigh is refused (exit 2)."""

from pathlib import Path

import pytest

from tirerr_cli.config import ConfigError, load_config
from tirerr_cli.sim.inputs import load_materials, load_mesh, load_road
from tirerr_cli.sim.tyre import PhaseSpec, TyreModelFactory

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def _factory(run, sets):
    cfg = load_config(ROOT / "configs" / "tiny.yaml", sets)
    return TyreModelFactory(cfg, load_mesh(run / "mesh.h5"), load_materials(run / "materials.h5"),
                            load_road(run / "road.h5")), cfg


def test_chassis_mass_from_the_load_or_by_hand(tiny_chain):
    _, run = tiny_chain
    fac, cfg = _factory(run, [])
    ld = fac.load()
    g = cfg.vehicle.gravity_m_s2
    # the load uses mesh.h5's tyre mass; independent: the masses the solver lumps on the nodes of
    # the model it runs (every node, cords included; the rim body's own mass taken off)
    model = fac.build(PhaseSpec("load", None, "loaded", True))
    assert ld["tyre_mass_kg"] == pytest.approx(model.total_mass() - cfg.vehicle.rim_mass_kg, rel=1e-9)
    assert ld["chassis_mass_kg"] == pytest.approx(3000 / g - 12.0 - ld["tyre_mass_kg"], rel=1e-12)
    assert ld["chassis_weight_n"] + ld["unsprung_mass_kg"] * g == pytest.approx(3000.0, rel=1e-12)
    fac2, _ = _factory(run, ["vehicle.chassis_mass_kg=200", "vehicle.wheel_load_n=4000"])
    ld2 = fac2.load()
    assert ld2["chassis_mass_kg"] == 200.0
    assert ld2["chassis_extra_force_n"] == pytest.approx(4000 - (200 + ld2["unsprung_mass_kg"]) * g, rel=1e-12)
    assert ld2["chassis_weight_n"] + ld2["unsprung_mass_kg"] * g == pytest.approx(4000.0, rel=1e-12)


def test_a_load_the_masses_cannot_give_is_refused(tiny_chain):
    _, run = tiny_chain
    # the config check passes (chassis + rim = 3038 N < 3100 N), the tyre's weight tips it over
    fac, _ = _factory(run, ["vehicle.chassis_mass_kg=298", "vehicle.wheel_load_n=3100"])
    with pytest.raises(ConfigError, match="cannot give this load"):
        fac.load()
    fac, _ = _factory(run, ["vehicle.wheel_load_n=200"])  # rim 118 N + tyre > 200 N
    with pytest.raises(ConfigError, match="no chassis mass can give it"):
        fac.load()


def test_the_smeared_tread_pattern_reaches_the_solver(tiny_chain):
    """mesh.h5's tread void fraction scales the tread's density (in the mesh) and its moduli (in
    the solver) by 1 - f; the other compounds run as fitted."""
    from tirerr_cli.mesh.schema import smeared_void_fraction

    cfg, run = tiny_chain
    fac, _ = _factory(run, [])
    model = fac.build(PhaseSpec("load", None, "loaded", True))
    mats = load_materials(run / "materials.h5")
    c = cfg.tyre.mesh.construction
    f = smeared_void_fraction(c.tread_void_ratio, c.tread_mm)
    assert f > 0.2 and fac.mesh.attrs["tread_void_fraction"] == pytest.approx(f)
    for mid, comp in enumerate(fac.material_components):
        m, r = model.materials[mid], mats.rubbers[comp if comp in mats.rubbers else "apex"]
        if comp == "tread":
            assert m.C10 == pytest.approx((1 - f) * r.C10_pa, rel=1e-12)
            assert m.K0 == pytest.approx((1 - f) * 2 / r.D1_per_pa, rel=1e-12)
            assert m.density == pytest.approx((1 - f) * r.density_kg_m3, rel=1e-12)
        elif comp in ("sidewall", "apex", "inner_liner"):
            assert m.C10 == pytest.approx(r.C10_pa, rel=1e-12)
