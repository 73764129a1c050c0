"""scripts/card_picture.py: the README's picture is the report's own summary card, read back out
of the card's HTML and drawn (with the run's commit and host in its caption)."""

import importlib.util
import json
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]


def _script():
    spec = importlib.util.spec_from_file_location("card_picture", ROOT / "scripts" / "card_picture.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_card_picture_holds_the_cards_numbers(tiny_chain, tmp_path):
    _, run = tiny_chain
    cp = _script()
    case, checks = cp.card_tables(run)
    res = json.loads((run / "results.json").read_text())
    values = dict((r[0], r[1]) for r in case)
    crr = next(v for k, v in values.items() if k.startswith("CRR, the paper's metric"))
    assert crr.startswith(f"{res['crr_effective']:.4g}")
    assert checks[0] == ["check", "value", "verdict", "section"]
    assert any(r[0].startswith("energy audit") for r in checks[1:])
    out = tmp_path / "card.png"
    note = cp.caption(run)
    cp.draw([case, checks], note, out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "host" in note and "commit" in note
