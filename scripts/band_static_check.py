"""The band test of characterize (tirerr_cli/sim/characterize.py, band_stiffness_tests) alone,
with its load, ramp and hold changed: its linearity and time-scale checks (docs/validation/characterization.md, "The band's
stiffness measured directly"). Inflates the run's tyre and runs the band tests at its pressure
and at 0 kPa; prints one JSON line per setting.

    python scripts/band_static_check.py CONFIG RUN_DIR [--set KEY=VALUE ...]
        [--accel 20] [--ramp 0.03] [--hold 0.03] (each may be repeated: one line per setting)
        [--modulus-factor 2]

RUN_DIR holds materials.h5 and mesh.h5 (the band runs go in RUN_DIR/characterize/static).
``--modulus-factor F`` is the check of whether the band's structure and pressure shares add
(docs/validation/characterization.md, "The band's stiffness measured directly"): every rubber's stress curves are written to
RUN_DIR/compounds_x<F>/ with their stresses times F (the relaxation curves, and so the Prony
series, unchanged). fit-materials and build-mesh run into RUN_DIR first, whatever the factor
(skipped when their inputs are unchanged). A diagnostic of
the model's sensitivity, never a material to run the tyre with."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from types import SimpleNamespace

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tirerr_cli.config import ConfigError, load_config  # noqa: E402
from tirerr_cli.materials.stage import CSV_KEYS, data_files  # noqa: E402
from tirerr_cli.sim import characterize as C  # noqa: E402
from tirerr_cli.sim.stage import SimulationRun  # noqa: E402
from tirerr_cli.sim.tyre import PhaseSpec  # noqa: E402
from tirerr_cli.stages import BY_NAME, execute  # noqa: E402

STRESS_CURVES = tuple(k for k in CSV_KEYS if k != "relaxation_csv")  # the stress curves


def scaled_curve(src: Path, dst: Path, factor: float) -> None:
    """Copy a stress curve (``strain`` or ``stretch``, ``nominal_stress_mpa``) with its stresses
    times ``factor``; comment and header lines unchanged."""
    out = []
    for line in src.read_text().splitlines():
        parts = line.split(",")
        try:
            _, stress = (float(v) for v in parts)
        except ValueError:  # a comment, the header
            out.append(line)
            continue
        out.append(f"{parts[0].strip()},{stress * factor:.10g}")
    dst.write_text("\n".join(out) + "\n")


def modulus_sets(cfg, run_dir: Path, factor: float) -> list[str]:
    """Write every rubber's stress curves scaled by ``factor`` under RUN_DIR/compounds_x<F>/ and
    return the --set overrides that point the config at them (the relaxation curves, normalised,
    stay: the Prony series is the same)."""
    data_files(cfg)  # a missing curve: the stage's own message (exit 2), before anything is written
    d = run_dir / f"compounds_x{factor:g}"
    d.mkdir(parents=True, exist_ok=True)
    sets = []
    for name, rc in cfg.materials.rubbers.items():
        for key in STRESS_CURVES:
            src = getattr(rc, key)
            if not src:
                continue
            dst = d / f"{name}_{key[:-4]}.csv"
            scaled_curve(Path(src), dst, factor)
            sets.append(f"materials.rubbers.{name}.{key}={dst.resolve()}")
    return sets


def prepare(config: Path, sets: list[str], run_dir: Path, factor: float = 1.0):
    """The config the band runs use, with RUN_DIR's materials.h5 and mesh.h5 made from it (fit-
    materials and build-mesh, each skipped when its inputs are unchanged): so a folder a run with
    another factor left behind is refitted, never used as it is."""
    if not (math.isfinite(factor) and factor > 0.0):
        raise ConfigError(f"--modulus-factor {factor}: allowed: a finite number > 0")
    cfg = load_config(config, sets)
    if factor != 1.0:
        cfg = load_config(config, list(sets) + modulus_sets(cfg, run_dir, factor))
    for stage in ("fit-materials", "build-mesh"):
        execute(BY_NAME[stage], cfg, run_dir, skip_unchanged=True)
    return cfg


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("config")
    ap.add_argument("run_dir")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--accel", type=float, action="append")
    ap.add_argument("--ramp", type=float, action="append")
    ap.add_argument("--hold", type=float, action="append")
    ap.add_argument("--modes", help="a characterize.json whose rim-fixed modes to put beside")
    ap.add_argument("--modulus-factor", type=float, default=1.0,
                    help="every rubber's moduli times this (fit-materials and build-mesh rerun into RUN_DIR)")
    a = ap.parse_args()
    rd = Path(a.run_dir)
    cfg = prepare(Path(a.config), a.set, rd, a.modulus_factor)
    work = rd / "characterize" / "static"
    C._share_upstream(rd, work)
    flat = C._flat_cfg(cfg, cfg.characterization.wheel_mode_speed_kmh)
    execute(BY_NAME["gen-road"], flat, work, skip_unchanged=True)
    extra = C.static_chain_extra(flat)
    sr = SimulationRun(SimpleNamespace(cfg=flat, run_dir=work, inputs_sha256="characterize", extra=extra))
    inflated = {"state": sr._phase_inflate(None)}
    mass = sr.fac.build(PhaseSpec("mass", None, "held", False))
    mass.build()
    modes = json.loads(Path(a.modes).read_text())["modes"] if a.modes else []
    n = max(len(a.accel or [1]), len(a.ramp or [1]), len(a.hold or [1]))
    for i in range(n):
        C.BAND_STATIC_ACCEL_M_S2 = (a.accel or [C.BAND_STATIC_ACCEL_M_S2])[min(i, len(a.accel or [0]) - 1)]
        C.BAND_STATIC_RAMP_S = (a.ramp or [C.BAND_STATIC_RAMP_S])[min(i, len(a.ramp or [0]) - 1)]
        C.BAND_STATIC_HOLD_S = (a.hold or [C.BAND_STATIC_HOLD_S])[min(i, len(a.hold or [0]) - 1)]
        t0 = time.perf_counter()
        band, _ = C.band_stiffness_tests(flat, work, sr, inflated, mass.nodal_mass_phys, extra)
        C.rayleigh_frequencies(band, modes)
        print(json.dumps({"modulus_factor": a.modulus_factor, "accel_m_s2": C.BAND_STATIC_ACCEL_M_S2, "ramp_s": C.BAND_STATIC_RAMP_S,
                          "hold_s": C.BAND_STATIC_HOLD_S, "wall_s": round(time.perf_counter() - t0, 1),
                          "band": band}), flush=True)


if __name__ == "__main__":
    try:
        main()
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
