"""A sweep's archive: each finished point's answer kept as one small JSON file, so that a study
longer than one session or one machine goes on across them (sweep file key `archive`).

A run folder holds hundreds of MB and its checkpoints live only as long as the machine; the
archive holds, per point, its summary row (the results a sweep reports: summary.csv,
ensemble.csv, the sweep report's tables, the cleat block, the folded Prony terms) under the
inputs hash its results.h5 carries. That hash chains everything the answer depends on (every
stage's config sections, the data files' content, the upstream hashes:
stages.expected_inputs_hashes) and can be computed before the run, so a point whose record
holds the same hash is the run `tirerr run` would skip as unchanged, and is taken from the
archive instead of being simulated again. A record is written only when the run's own
results.h5 carries the hash expected before it (inputs edited while a sweep runs are not filed
under the old ones), one file per point and hash (`<point>.<hash[:16]>.json`), so other inputs
never overwrite it.

The record names the code that computed the answer as its artefacts do (provenance.py: the
package's source hash, the git commit, the host, from sim.h5 and results.h5), and the sweep
says when its points come from more than one version of the code; it does not refuse them (a
fix elsewhere would otherwise void every finished point), so docs/studies/paper.md states the
commits.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import math
from pathlib import Path
from typing import Any

from .. import __version__
from ..artefacts import stored_inputs_sha256, write_json

log = logging.getLogger("tirerr")

RECORD_VERSION = 1
PROVENANCE_KEYS = ("code_sha256", "git_commit", "host", "tirerr_version", "created_utc")


def record_path(archive: Path, pid: str, results_sha256: str) -> Path:
    return Path(archive) / f"{pid}.{results_sha256[:16]}.json"


def load(archive: Path, pid: str, results_sha256: str, result_key: str = "crr_effective") -> dict | None:
    """The point's archived row when a record of these inputs exists; None when there is none,
    or when it is not a whole record of a finished point (said in the log: the point runs
    again and its record is rewritten)."""
    p = record_path(archive, pid, results_sha256)
    if not p.is_file():
        return None
    try:
        rec = json.loads(p.read_text())
        ok = (isinstance(rec, dict) and rec.get("record_version") == RECORD_VERSION
              and rec.get("results_inputs_sha256") == results_sha256 and isinstance(rec.get("row"), dict)
              and rec["row"].get("status") == "ok" and rec["row"].get(result_key) is not None)
        if not ok:
            raise ValueError("not the record of a finished point with these inputs")
        row = dict(rec["row"])
        sim = rec.get("sim") or {}
        row["code_sha256"] = sim.get("code_sha256")
        row["git_commit"] = sim.get("git_commit")
        return row
    except (OSError, ValueError, TypeError) as exc:
        log.warning("archive %s is damaged (%s): the point runs again and its record is rewritten", p, exc)
        return None


def artefact_provenance(path: Path) -> dict[str, str] | None:
    import h5py

    try:
        with h5py.File(path, "r") as f:
            return {k: str(f.attrs[k]) for k in PROVENANCE_KEYS if k in f.attrs}
    except OSError:
        return None


def _sim_meta(run_dir: Path) -> dict:
    import h5py

    try:
        with h5py.File(run_dir / "sim.h5", "r") as f:
            return json.loads(f.attrs["meta_json"]) if "meta_json" in f.attrs else {}
    except (OSError, ValueError):
        return {}


def save(archive: Path, pid: str, results_sha256: str, row: dict[str, Any], keys: list[str],
         result_keys: tuple[str, ...]) -> Path | None:
    """Write the point's record (atomically) from its finished run folder: its grid keys,
    results, wall time, cleat block, folded Prony terms and the provenance its sim.h5 and
    results.h5 carry. None, and nothing written, when the run folder's results.h5 does not
    carry the expected hash (its inputs changed after the sweep computed it) or the row has
    no result."""
    run_dir = Path(row.get("run_dir") or "")
    stored = stored_inputs_sha256(run_dir / "results.h5")
    if stored != results_sha256:
        log.warning("archive: %s not kept: its results.h5 carries inputs hash %s, the sweep expected %s "
                    "(a config or data file changed while the sweep ran?)", pid, (stored or "none")[:12],
                    results_sha256[:12])
        return None
    if row.get("status") != "ok" or row.get("crr_effective") is None:
        return None
    cleat = None
    try:
        cleat = json.loads((run_dir / "results.json").read_text()).get("cleat")
    except (OSError, ValueError, AttributeError):
        pass
    rec = {
        "record_version": RECORD_VERSION,
        "point": {k: row.get(k) for k in keys},
        "results_inputs_sha256": results_sha256,
        "row": {k: row.get(k) for k in (*keys, *result_keys, "wall_s")} | {"status": "ok", "cleat": cleat,
                                                                            "prony_folded": _sim_meta(run_dir).get("prony_folded")},
        "sim": artefact_provenance(run_dir / "sim.h5"),
        "results": artefact_provenance(run_dir / "results.h5"),
        "archived_by": __version__,
        "archived_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    return write_json(record_path(archive, pid, results_sha256), rec)


def code_versions(rows: list[dict]) -> dict[str, list[str]]:
    """The code that simulated each finished point (sim.h5's package source hash and commit, or
    'unknown' for an artefact written before provenance was stamped) -> the points' ids."""
    out: dict[str, list[str]] = {}
    for r in rows:
        if r.get("status") != "ok":
            continue
        c = r.get("code_sha256")
        label = f"{c[:12]} ({r.get('git_commit') or 'no commit'})" if c else "unknown"
        out.setdefault(label, []).append(str(r.get("point_id") or Path(str(r.get("run_dir") or "?")).name))
    return out


TABLE_COLS = ("crr_effective", "crr_signed", "crr_tyre_loss", "fz_n", "wall_s")


def records(archive: Path) -> list[tuple[dict, dict, str]]:
    """The archive's whole records in name order: (point, row, the commit that simulated it);
    a file that is not a whole record is left out."""
    recs = []
    for p in sorted(Path(archive).glob("*.json")):
        try:
            rec = json.loads(p.read_text())
            row, point = rec["row"], rec["point"]
        except (OSError, ValueError, KeyError, TypeError):
            continue
        recs.append((point, row, (rec.get("sim") or {}).get("git_commit") or "unknown"))
    return recs


def table(archive: Path) -> str:
    """The archive's records as a Markdown table (points in name order): the point, its
    results, the simulate wall time and the commit that simulated it."""
    recs = records(archive)
    if not recs:
        return ""
    keys = list(recs[0][0])
    head = "| " + " | ".join([*keys, *TABLE_COLS, "commit"]) + " |"
    lines = [head, "|" + "---|" * (len(keys) + len(TABLE_COLS) + 1)]
    for point, row, commit in recs:
        vals = [str(point.get(k)) for k in keys]
        vals += ["" if row.get(c) is None else (f"{row[c]:.5g}" if isinstance(row[c], float) else str(row[c]))
                 for c in TABLE_COLS]
        lines.append("| " + " | ".join([*vals, commit[:7] + ("+" if commit.endswith("+") else "")]) + " |")
    return "\n".join(lines)


ENSEMBLE_COLS = ("crr_effective", "crr_signed", "crr_tyre_loss")
# a roughness study's records carry these too (issue 34): shown where any record has them
ROUGHNESS_COLS = ("iri_m_per_km", "crr_damper", "contact_loss_fraction", "damper_linear_ratio")


def ensemble_table(archive: Path) -> str:
    """The archive's points over road seeds (post/ensemble.py, as the sweep's ensemble.csv and
    report compute them): per condition the number of seeds and each metric's mean with its
    Student-t 95 % interval (none from one seed), then per condition other than speed and each
    metric the verdict on a trend with speed from the per-seed slopes, and for a grid key with
    two levels (the runway) the difference between them per condition with its Welch 95 %
    interval (ensemble.two_level_differences, as the sweep report computes it; the levels in
    the order the records' names list them, where the sweep report takes the grid's).
    Markdown; empty when the archive holds no record."""
    from .ensemble import ensemble_rows, slope_text, speed_trend, two_level_differences
    from .iri_trend import seed_slope_rows, seed_slope_text, trend_rows, trend_text

    recs = records(archive)
    if not recs:
        return ""
    keys = list(recs[0][0])
    rows = [{**row, **point} for point, row, _ in recs]
    cols = ENSEMBLE_COLS + tuple(c for c in ROUGHNESS_COLS if any(r.get(c) is not None for r in rows))
    gkeys, ens = ensemble_rows(rows, keys)
    # numbers in numeric order (30 before 120), names in text order
    ens.sort(key=lambda e: tuple((0, e[k], "") if isinstance(e[k], (int, float)) else (1, 0, str(e[k]))
                                 for k in gkeys))

    def cell(e, m):
        mean, lo, hi = e[f"{m}_mean"], e[f"{m}_ci95_low"], e[f"{m}_ci95_high"]
        return f"{mean:.5g}" if math.isnan(lo) else f"{mean:.5g} [{lo:.5g}, {hi:.5g}]"

    lines = ["| " + " | ".join([*gkeys, "seeds", *(f"{m} mean [95 % CI]" for m in cols)]) + " |",
             "|" + "---|" * (len(gkeys) + 1 + len(cols))]
    for e in ens:
        lines.append("| " + " | ".join([*(str(e[k]) for k in gkeys), str(e["n_seeds"]),
                                        *(cell(e, m) for m in cols)]) + " |")
    lines.append("")
    if "iri_m_per_km" in cols:   # CRR against IRI per speed, as iri_trend.csv gives it
        by_seed = seed_slope_rows(rows, keys)
        for t in trend_rows(rows, keys):
            q = {"yes": "; quadratic term needed at 95 %", "no": "; quadratic term not needed at 95 %"}.get(
                t["quadratic_needed"], "")
            lines.append(f"- {t['metric']} at {t['speed_kmh']:g} km/h against IRI: slope "
                         f"{t['slope_per_iri']:.4g} per m/km [{t['slope_ci95_low']:.4g}, {t['slope_ci95_high']:.4g}], "
                         f"{trend_text(t)}{q}; {seed_slope_text(by_seed[(t['speed_kmh'], t['metric'])])}")
    for m in ENSEMBLE_COLS:
        for cond, res in sorted(speed_trend(rows, keys, m).items(), key=lambda kv: str(kv[0])):
            lines.append(f"- {m}, {', '.join(str(c) for c in cond) or 'all'} ({res['n_seeds']} seeds with every "
                         f"speed): {res['verdict']}{slope_text(res['slope'])}")
    for m in ENSEMBLE_COLS:
        for d in two_level_differences(rows, keys, m):
            cond = ", ".join(f"{k}={v}" for k, v in d["condition"].items()) or "all points"
            ci = ("" if math.isnan(d["ci95_low"])
                  else f" [{d['ci95_low']:.5g}, {d['ci95_high']:.5g}]")
            lines.append(f"- {m}, {d['key']}: {d['levels'][1]} - {d['levels'][0]} at {cond} "
                         f"({d['levels'][0]} {d['n_a']} seeds, {d['levels'][1]} {d['n_b']}): "
                         f"{d['diff']:.5g}{ci}: {d['verdict']}")
    return "\n".join(lines)


if __name__ == "__main__":
    import sys

    args = [a for a in sys.argv[1:] if a != "--ensemble"]
    folder = Path(args[0] if args else "studies/paper")
    print(ensemble_table(folder) if "--ensemble" in sys.argv[1:] else table(folder))
