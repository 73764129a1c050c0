"""Report section: the solver's verification table, as `tirerr verify --json` last wrote it
(RUN/verify.json, else <output_dir>/verify.json; `make verify` writes runs/verify.json)."""

from __future__ import annotations

import json
from pathlib import Path


def section(cfg, run_dir: Path, fig_dir: Path):
    from .html import Section, table

    for p in (Path(run_dir) / "verify.json", Path(cfg.output_dir) / "verify.json"):
        if p.is_file():
            rows = json.loads(p.read_text())
            break
    else:
        return None
    body = table(
        ["case", "reference", "computed", "error", "tolerance", "status"],
        [[r["case"], f"{r['reference']} = {r['reference_value']}", r["computed"], float(r["error"]),
          float(r["tolerance"]), r["status"]] for r in rows],
        fmt="{:.3g}",
    )
    n_ok = sum(r["status"] == "PASS" for r in rows)
    body = f"<p>{n_ok}/{len(rows)} cases pass (from <code>{p}</code>).</p>" + body
    return Section("Verification of the solver", body)
