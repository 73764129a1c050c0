"""The steady report: RUN/steady_report.html with the section's loss density (where the tyre
dissipates) and the loss per revolution by component at each speed."""

from __future__ import annotations

import html

import numpy as np

from ..artefacts import atomic_path, write_text

FIGURE = "steady_loss_density.png"


def loss_density_figure(path, res: dict) -> None:
    """The section (sector 0's plane, r against y) coloured by the loss per revolution per unit
    volume at the lowest and highest speed, on one log scale."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import LogNorm

    L = res["rings"]
    dens = (L["prony_hex_j"] + L["prony_hourglass_j"] + L["rayleigh_j"]) / L["ring_volume_m3"][None, :]
    quads = np.stack([res["quad_y_m"], res["quad_r_m"]], axis=-1) * 1e3
    picks = sorted({0, len(res["speeds_kmh"]) - 1})
    pos = dens[picks][dens[picks] > 0]
    lo, hi = (float(pos.min()), float(pos.max())) if pos.size else (1e-3, 1.0)
    lo = max(lo, hi * 1e-4)
    fig, axes = plt.subplots(1, len(picks), figsize=(5.2 * len(picks), 4.6), squeeze=False)
    for ax, s in zip(axes[0], picks):
        pc = PolyCollection(quads, array=np.clip(dens[s], lo, hi), cmap="inferno", norm=LogNorm(lo, hi),
                            edgecolors="none")
        ax.add_collection(pc)
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_xlabel("y [mm]")
        ax.set_ylabel("r [mm]")
        ax.set_title(f"{res['speeds_kmh'][s]:g} km/h: loss per revolution per volume")
    fig.colorbar(pc, ax=axes[0].tolist(), label="J/m$^3$ per revolution")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)


def write_report(run_dir, js: dict, res: dict) -> None:
    loss_density_figure(run_dir / FIGURE, res)
    names = res["components"]
    head = "".join(f"<th>{html.escape(n)} [J]</th>" for n in names)
    rows = []
    for k, crr in js["crr_tyre_loss"].items():
        per = js["loss_per_revolution_j"][k]
        cells = "".join(f"<td>{per[n]:.3f}</td>" for n in names)
        rows.append(f"<tr><td>{k}</td><td>{crr:.5f}</td>{cells}<td>{100 * js['hourglass_share'][k]:.1f} %</td></tr>")
    label = ""
    if "label" in js:
        lb = js["label"]
        label = (f"<h2>Label (ISO 28580 conditions)</h2><p>load index {lb['load_index']} ({lb['load_version']}): "
                 f"{lb['wheel_load_n']:.0f} N, {lb['inflation_kpa']:g} kPa, {lb['speed_kmh']:g} km/h; flat-road CRR "
                 f"{lb['crr_flat']:.5f}, on the {lb['drum_diameter_m']:g} m drum (Clark, x{lb['clark_factor']:.3f}) "
                 f"{lb['crr_drum_n_per_kn']:.2f} N/kN: class <b>{lb['fuel_efficiency_class']}</b> of "
                 f"{html.escape(lb['regulation'])} ({html.escape(lb['class_limits'])}).</p>")
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>steady state</title></head><body>
<h1>Steady rolling from the loaded static state (strain-cycle method)</h1>
<p>Free-rolling radius {js['rolling_radius_m'] * 1e3:.1f} mm, static road load {js['fz_n']:.0f} N; static state
{js['wall_static_s']:.1f} s ({html.escape(str(js['static_state']))}), strain cycle {js['wall_cycle_s']:.2f} s.
The loss is viscoelastic only (Prony with the physical hourglass' share, Rayleigh beta): no friction, contact
damping, bulk viscosity or inertia (PHYSICS §5.6).</p>
<table border="1" cellspacing="0" cellpadding="3"><tr><th>speed [km/h]</th><th>CRR (tyre loss)</th>{head}
<th>hourglass share</th></tr>
{''.join(rows)}</table>{label}
<h2>Where the tyre dissipates</h2><img src="{FIGURE}" alt="loss density of the section">
</body></html>
"""
    write_text(run_dir / "steady_report.html", page)
