"""Config schema of the `vehicle`, `contact` and `simulation` sections (PHYSICS §3)."""

from __future__ import annotations

from pydantic import Field

from ..schema_base import Strict


class SuspensionCfg(Strict):
    stiffness_n_per_m: float = Field(30000.0, gt=0, le=1e8)
    damping_ns_per_m: float = Field(1500.0, ge=0, le=1e7)


class VehicleCfg(Strict):
    speed_kmh: float = Field(30.0, gt=0, le=300)
    chassis_mass_kg: float = Field(306.0, gt=0, le=20000)
    gravity_m_s2: float = Field(9.8, gt=0, le=100)
    suspension: SuspensionCfg = SuspensionCfg()
    rim_mass_kg: float = Field(12.0, gt=0, le=1000)
    rim_inertia_kg_m2: float = Field(0.6, gt=0, le=1000)


class ContactCfg(Strict):
    friction: float = Field(1.0, ge=0, le=5)
    penalty_scale: float = Field(1.0, gt=0, le=1000)
    damping_ratio: float = Field(0.2, ge=0, le=2)


class SimulationCfg(Strict):
    time_step_safety: float = Field(0.9, gt=0, le=1)
    target_dt_s: float | None = Field(None, gt=0)
    # Flanagan-Belytschko stiffness kappa (1 = exact pure bending of a cube).  0.25, not the
    # 0.1 of metal crash models: at 0.1 the stiff apex compound, squeezed between main ply and
    # turn-up, lets an hourglass zig-zag grow during inflation (~1 mm, AE/IE 12 % on the paper
    # mesh); 0.25 and 0.5 suppress it (AE/IE 1.1 % and 1.8 % after inflation), and on a
    # one-layer mesh, where bending goes through this stiffness, AE grows with kappa (0.5 gave
    # 5 % on the quick-start), so the smaller stable value (issue notes give the study).
    hourglass_coefficient: float = Field(0.25, ge=0, le=1)
    history_interval_s: float = Field(2e-4, gt=0)
    frame_interval_s: float = Field(0.02, gt=0)
    checkpoint_interval_s: float = Field(120.0, gt=0)
    threads: int = Field(0, ge=0, le=256)
    inflation_time_s: float = Field(0.02, gt=0)
    settle_time_s: float = Field(0.12, ge=0)
    energy_error_limit: float = Field(0.05, gt=0, le=10)
