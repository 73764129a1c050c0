"""The roughness study's CRR-against-IRI figure and trend table from its archive alone (no run
folders): `python scripts/roughness_figure.py [ARCHIVE] [PNG] [--measured LABEL=RUN ...]`
(defaults studies/roughness, docs/img/roughness_iri.png; RUN a run folder on a measured road
whose results.json is drawn as a star beside the classes, not fitted). The figure is the sweep
report's (post/sweep_roughness.py), the lines are iri_trend.csv's rows as the sweep writes them
(post/iri_trend.py); then the README's class table: per speed and class the seeds' means with
their Student-t 95 % intervals (post/ensemble.py), a point that lost contact for more than 1 % of its window counted apart;
the slope table (iri_trend.csv's rows: per m/km and in % of the flat-road CRR, with the quadratic
verdict) and the FE / linear damper ratio by seed, as the docs page prints them."""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
from pathlib import Path

import numpy as np

from tirerr_cli.post import sweep_archive
from tirerr_cli.post.ensemble import SEED_KEY, SPEED_KEY, group_by_condition, t_interval
from tirerr_cli.post.iri_trend import (
    CONTACT_LOSS_LIMIT,
    FLAT_SURFACE,
    IRI_KEY,
    SURFACE_KEY,
    lifts_off,
    seed_slope_rows,
    seed_slope_text,
    trend_rows,
    trend_text,
    trend_verdict,
)
from tirerr_cli.post.sweep_roughness import figure
from tirerr_cli.road.psd import surface_psd

TABLE_METRICS = ("crr_tyre_loss", "crr_damper", "crr_signed")


def _span(values: list[float]) -> str:
    """'lo-hi' at two decimals, one number where they print the same."""
    lo, hi = f"{min(values):.2f}", f"{max(values):.2f}"
    return lo if lo == hi else f"{lo}-{hi}"


def _cell(values: list[float]) -> str:
    t = t_interval(values)
    if t["n"] < 2:
        return f"{t['mean']:.4g}"
    return f"{t['mean']:.4g} [{t['ci95_low']:.4g}, {t['ci95_high']:.4g}]"


def class_table(rows: list[dict], keys: list[str]) -> str:
    """Per condition (speed and surface, post/ensemble.py's grouping): the seeds, the mean IRI,
    each metric's mean [95 %], the FE / linear damper ratio's range and the largest contact loss;
    the points that lost contact for more than CONTACT_LOSS_LIMIT of their window are their own
    row (the fits leave them out)."""
    out = ["| km/h | road | seeds | IRI (m/km) | crr_tyre_loss [95 %] | crr_damper [95 %] | "
           "crr_signed [95 %] | FE / linear damper | contact lost (largest) |", "|---" * 9 + "|"]
    gkeys, groups = group_by_condition(rows, keys)
    table = []
    for cond, rs in groups.items():
        c = dict(zip(gkeys, cond))
        for lost in (False, True):
            group = sorted((r for r in rs if lifts_off(r) == lost), key=lambda r: r[SEED_KEY])
            if group:
                table.append((float(c[SPEED_KEY]), lost, float(np.mean([r[IRI_KEY] for r in group])),
                              c[SURFACE_KEY], group))
    for speed, lost, iri, surface, group in sorted(table, key=lambda t: t[:3]):
        ratios = [float(r["damper_linear_ratio"]) for r in group]
        loss = max(float(r["contact_loss_fraction"]) for r in group)
        name = surface_psd(surface).label + (f": contact lost > {CONTACT_LOSS_LIMIT:.0%} (not fitted)" if lost else "")
        seeds = ",".join(str(r[SEED_KEY]) for r in group)
        cells = [_cell([float(r[m]) for r in group]) for m in TABLE_METRICS]
        lost_cell = f"**{100 * loss:.1f} %**" if lost else ("0" if loss == 0 else f"{100 * loss:.2f} %")
        out.append(f"| {speed:g} | {name} | {seeds} | {iri:.2f} | " + " | ".join(cells) + f" | {_span(ratios)} | {lost_cell} |")
    return "\n".join(out)


def slope_table(trend: list[dict], seeds: dict[tuple, dict]) -> str:
    """iri_trend.csv's rows (post/iri_trend.trend_rows) as the docs' table: per speed and metric the
    points fitted, the slope per m/km [95 %], the slope in % of the flat-road CRR [95 %] (": no
    trend" where that interval holds 0), whether the quadratic term is needed at 95 %, and the
    same slope seed by seed (iri_trend.seed_slope_rows / seed_slope_text: each seed's own line, the
    interval over the seeds, its verdict)."""
    out = ["| speed | metric | points | slope per m/km [95 %] | % of the flat-road CRR per m/km [95 %] | "
           "quadratic term needed | seed by seed: % per m/km [95 % over the seeds] |", "|---" * 7 + "|"]
    for t in trend:
        per_seed = seed_slope_text(seeds[(t["speed_kmh"], t["metric"])]).removeprefix("seed by seed ")
        lo, hi = sorted((t["slope_percent_ci95_low"], t["slope_percent_ci95_high"]))
        flat = ": no trend" if trend_verdict(t) == "no trend" else ""
        out.append(f"| {t['speed_kmh']:g} | {t['metric']} | {t['n_points']} | {t['slope_per_iri']:.2e} "
                   f"[{t['slope_ci95_low']:.2e}, {t['slope_ci95_high']:.2e}] | {t['slope_percent_of_flat']:+.3g} "
                   f"[{lo:+.3g}, {hi:+.3g}]{flat} | {t['quadratic_needed'] or 'n/a'} | {per_seed} |")
    return "\n".join(out)


def ratio_by_seed(rows: list[dict]) -> list[str]:
    """The FE / linear damper ratio's range per speed and seed over the rough classes that keep
    contact, and apart the classes that lost it (the smooth runway's ratio, of a damper loss ~1e-7
    of Fz, means nothing and is left out)."""
    out = []
    rough = [r for r in rows if r[SURFACE_KEY] != FLAT_SURFACE and r.get("damper_linear_ratio") is not None]
    for speed, seed in sorted({(float(r[SPEED_KEY]), int(r[SEED_KEY])) for r in rough}):
        at = sorted((r for r in rough if float(r[SPEED_KEY]) == speed and int(r[SEED_KEY]) == seed),
                    key=lambda r: r[SURFACE_KEY])
        parts = []
        for lost in (False, True):
            grp = [r for r in at if lifts_off(r) == lost]
            if grp:
                cls = ",".join(r[SURFACE_KEY].removeprefix("iso8608_") for r in grp)
                parts.append(f"{cls}{' (contact lost)' if lost else ''} "
                             f"{_span([float(r['damper_linear_ratio']) for r in grp])}")
        out.append(f"{speed:g} km/h seed {seed}: " + "; ".join(parts))
    return out


def main(archive: Path, png: Path, measured: list[str] = ()) -> None:
    recs = sweep_archive.records(archive)
    if not recs:
        raise SystemExit(f"{archive}: no records")
    keys = list(recs[0][0])
    rows = [{**row, **point} for point, row, _ in recs]
    runs = []
    for m in measured:
        label, _, run = m.partition("=")
        res = json.loads((Path(run) / "results.json").read_text())
        runs.append((label, res))
        print(f"{label} ({run}): {res['speed_kmh']:g} km/h, IRI {res['iri_m_per_km']:.1f} m/km, "
              + ", ".join(f"{k} {res[k]:.4g}" for k in (*TABLE_METRICS, "damper_linear_ratio",
                                                          "contact_loss_fraction")))
    with tempfile.TemporaryDirectory() as tmp:
        out = figure(rows, keys, Path(tmp), tuple(runs))
        png.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(Path(tmp) / out, png)
    print(f"{png}: {len(rows)} points, commits {sorted({c[:7] for _, _, c in recs})}")
    trend = trend_rows(rows, keys)
    for t in trend:
        print(f"{t['speed_kmh']:g} km/h {t['metric']}: slope {t['slope_per_iri']:.4g} per m/km "
              f"[{t['slope_ci95_low']:.4g}, {t['slope_ci95_high']:.4g}], {trend_text(t)}, "
              f"quadratic needed: {t['quadratic_needed'] or 'n/a'}")
    print()
    print(class_table(rows, keys))
    print()
    print(slope_table(trend, seed_slope_rows(rows, keys)))
    print()
    print("FE / linear damper ratio by seed:")
    print("\n".join(ratio_by_seed(rows)))


def _measured_arg(m: str) -> str:
    """LABEL=RUN with RUN a run folder holding results.json (argparse: bad input exits 2)."""
    label, _, run = m.partition("=")
    if not label or not run or not (Path(run) / "results.json").is_file():
        raise argparse.ArgumentTypeError(f"{m!r}: give LABEL=RUN, RUN a run folder with a results.json")
    return m


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("archive", nargs="?", default="studies/roughness", type=Path)
    ap.add_argument("png", nargs="?", default="docs/img/roughness_iri.png", type=Path)
    ap.add_argument("--measured", action="append", default=[], metavar="LABEL=RUN", type=_measured_arg)
    a = ap.parse_args()
    main(a.archive, a.png, a.measured)
