"""The roughness study's CRR-against-IRI figure and trend table from its archive alone (no run
folders): `python scripts/roughness_figure.py [ARCHIVE] [PNG] [--measured LABEL=RUN ...]`
(defaults studies/roughness, docs/img/roughness_iri.png; RUN a run folder on a measured road
whose results.json is drawn as a star beside the classes, not fitted). The figure is the sweep
report's (post/sweep_roughness.py), the lines are iri_trend.csv's rows as the sweep writes them (post/iri_trend.py); then the README's
class table: per speed and class the seeds' means with their Student-t 95 % intervals
(post/ensemble.py), a point that lost contact for more than 1 % of its window counted apart."""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
from pathlib import Path

from tirerr_cli.post import sweep_archive
from tirerr_cli.post.ensemble import t_interval
from tirerr_cli.post.iri_trend import lifts_off, trend_rows, trend_text
from tirerr_cli.post.sweep_roughness import figure

SURFACES = {"smooth_runway": "smooth runway", **{f"iso8608_{c}": f"ISO 8608 {c}" for c in "ABCDEFGH"}}
TABLE_METRICS = ("crr_tyre_loss", "crr_damper", "crr_signed")


def _cell(values: list[float]) -> str:
    t = t_interval(values)
    if t["n"] < 2:
        return f"{t['mean']:.4g}"
    return f"{t['mean']:.4g} [{t['ci95_low']:.4g}, {t['ci95_high']:.4g}]"


def class_table(rows: list[dict]) -> str:
    """Per speed and surface: the seeds, the mean IRI, each metric's mean [95 %], the FE / linear
    damper ratio's range and the largest contact loss; the points that lost contact for more
    than 1 % of their window are their own row (the fits leave them out)."""
    out = ["| km/h | road | seeds | IRI (m/km) | crr_tyre_loss [95 %] | crr_damper [95 %] | "
           "crr_signed [95 %] | FE / linear damper | contact lost (largest) |", "|---" * 9 + "|"]
    ok = [r for r in rows if r.get("status") == "ok"]
    for v in sorted({float(r["vehicle.speed_kmh"]) for r in ok}):
        for s in SURFACES:
            at = [r for r in ok if float(r["vehicle.speed_kmh"]) == v and r.get("road.surface") == s]
            for lost, group in ((False, [r for r in at if not lifts_off(r)]), (True, [r for r in at if lifts_off(r)])):
                if not group:
                    continue
                ratios = [float(r["damper_linear_ratio"]) for r in group]
                loss = max(float(r["contact_loss_fraction"]) for r in group)
                name = SURFACES[s] + (": contact lost > 1 % (not fitted)" if lost else "")
                seeds = ",".join(str(r["road.seed"]) for r in sorted(group, key=lambda r: r["road.seed"]))
                iri = sum(float(r["iri_m_per_km"]) for r in group) / len(group)
                ratio = f"{min(ratios):.2f}" if len(ratios) == 1 else f"{min(ratios):.2f}-{max(ratios):.2f}"
                cells = [_cell([float(r[m]) for r in group]) for m in TABLE_METRICS]
                lost_cell = f"**{100 * loss:.1f} %**" if lost else ("0" if loss == 0 else f"{100 * loss:.2f} %")
                out.append(f"| {v:g} | {name} | {seeds} | {iri:.2f} | " + " | ".join(cells) + f" | {ratio} | {lost_cell} |")
    return "\n".join(out)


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
    for t in trend_rows(rows, keys):
        print(f"{t['speed_kmh']:g} km/h {t['metric']}: slope {t['slope_per_iri']:.4g} per m/km "
              f"[{t['slope_ci95_low']:.4g}, {t['slope_ci95_high']:.4g}], {trend_text(t)}, "
              f"quadratic needed: {t['quadratic_needed'] or 'n/a'}")
    print()
    print(class_table(rows))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("archive", nargs="?", default="studies/roughness", type=Path)
    ap.add_argument("png", nargs="?", default="docs/img/roughness_iri.png", type=Path)
    ap.add_argument("--measured", action="append", default=[], metavar="LABEL=RUN")
    a = ap.parse_args()
    main(a.archive, a.png, a.measured)
