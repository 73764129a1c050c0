"""The roughness study's CRR-against-IRI figure and trend table from its archive alone (no run
folders): `python scripts/roughness_figure.py [ARCHIVE] [PNG]` (defaults studies/roughness,
docs/img/roughness_iri.png). The figure is the sweep report's (post/sweep_roughness.py), the
lines are iri_trend.csv's rows as the sweep writes them (post/iri_trend.py)."""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

from tirerr_cli.post import sweep_archive
from tirerr_cli.post.iri_trend import trend_rows, trend_text
from tirerr_cli.post.sweep_roughness import figure


def main(archive: Path, png: Path) -> None:
    recs = sweep_archive.records(archive)
    if not recs:
        raise SystemExit(f"{archive}: no records")
    keys = list(recs[0][0])
    rows = [{**row, **point} for point, row, _ in recs]
    with tempfile.TemporaryDirectory() as tmp:
        out = figure(rows, keys, Path(tmp))
        png.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(Path(tmp) / out, png)
    print(f"{png}: {len(rows)} points, commits {sorted({c[:7] for _, _, c in recs})}")
    for t in trend_rows(rows, keys):
        print(f"{t['speed_kmh']:g} km/h {t['metric']}: slope {t['slope_per_iri']:.4g} per m/km "
              f"[{t['slope_ci95_low']:.4g}, {t['slope_ci95_high']:.4g}], {trend_text(t)}, "
              f"quadratic needed: {t['quadratic_needed'] or 'n/a'}")


if __name__ == "__main__":
    a = sys.argv[1:]
    main(Path(a[0] if a else "studies/roughness"), Path(a[1] if len(a) > 1 else "docs/img/roughness_iri.png"))
