"""The README's picture of the report's summary card, from a real run folder.

    python scripts/card_picture.py RUN_DIR docs/img/summary_card.png

Builds the card exactly as the report does (tirerr_cli.report.card.summary_card, from the run's
results.json, sim.h5 and road.h5 and the config stored in results.h5), reads its two tables back
out of the HTML and draws them with matplotlib, with a caption naming the run, its commit, host
and simulate wall time (so the picture carries its provenance). No browser needed.
"""

from __future__ import annotations

import argparse
import html.parser
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

from tirerr_cli.artefacts import read_artefact, read_config_yaml  # noqa: E402
from tirerr_cli.config import validate  # noqa: E402
from tirerr_cli.report.card import summary_card  # noqa: E402


class _Tables(html.parser.HTMLParser):
    """The card's tables as lists of rows of cell text (th and td alike)."""

    def __init__(self):
        super().__init__()
        self.tables: list[list[list[str]]] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append(" ".join("".join(self._cell).split()))
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def card_tables(run_dir: Path) -> list[list[list[str]]]:
    cfg = validate(yaml.safe_load(read_config_yaml(run_dir / "results.h5")))
    card = summary_card(cfg, run_dir, anchors={})
    if card is None:
        raise SystemExit(f"{run_dir}: no results.json; run postprocess first")
    parser = _Tables()
    parser.feed(card)
    return parser.tables


def caption(run_dir: Path) -> str:
    with read_artefact(run_dir / "results.h5") as f:
        commit, host = str(f.attrs.get("git_commit", "?")), str(f.attrs.get("host", "?"))
    with read_artefact(run_dir / "sim.h5") as f:
        wall = float(f.attrs.get("wall_s", float("nan")))
    return (f"the summary card of {run_dir.name}: commit {commit}, host {host}, "
            f"simulate {wall / 60:.1f} min (scripts/card_picture.py)")


def draw(tables: list[list[list[str]]], note: str, out: Path) -> None:
    widths = ([34, 78], [58, 12, 10, 12])  # characters per column: the case, the checks
    blocks = []
    for table, w in zip(tables, widths):
        rows = [[textwrap.fill(c, w[min(i, len(w) - 1)]) for i, c in enumerate(r)] for r in table]
        blocks.append(rows)
    n_lines = sum(max(c.count("\n") + 1 for c in r) for b in blocks for r in b)
    fig = plt.figure(figsize=(11.5, 0.24 * n_lines + 1.2), dpi=110)
    fig.text(0.01, 0.995, "Summary", va="top", fontsize=14, weight="bold")
    y = 0.995 - 0.35 / fig.get_figheight()
    for bi, rows in enumerate(blocks):
        w = widths[bi]
        total = sum(w)
        for r in rows:
            h = max(c.count("\n") + 1 for c in r)
            x = 0.01
            for i, c in enumerate(r):
                bold = (bi == 0 and i == 0) or (bi == 1 and r is rows[0])
                color = {"PASS": "#1a7f37", "outside": "#b42318"}.get(c, "black")
                fig.text(x, y, c, va="top", fontsize=8.5, family="DejaVu Sans",
                         weight="bold" if bold or color != "black" else "normal", color=color)
                x += 0.98 * w[min(i, len(w) - 1)] / total
            y -= (0.24 * h + 0.04) / fig.get_figheight()
            fig.add_artist(plt.Line2D([0.01, 0.99], [y + 0.02 / fig.get_figheight()] * 2, lw=0.4, color="#bbb"))
        y -= 0.2 / fig.get_figheight()
    fig.text(0.01, 0.005, note, fontsize=7, color="#555")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("out", type=Path)
    a = ap.parse_args()
    draw(card_tables(a.run_dir), caption(a.run_dir), a.out)
    print(a.out)


if __name__ == "__main__":
    main()
