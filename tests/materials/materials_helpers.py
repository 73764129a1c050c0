"""Helpers shared by the materials tests (a uniquely named module, not `conftest`, so that
importing it cannot pick up another test folder's conftest)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tirerr_cli" / "data"


def write_csv(path: Path, header: str, rows: list[tuple], comment: str = "# test data") -> Path:
    lines = [comment, header] + [",".join(str(v) for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path
