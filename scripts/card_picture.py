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
    name = yaml.safe_load(read_config_yaml(run_dir / "results.h5")).get("name", run_dir.name)
    return (f"the summary card of a run of {name} (tirerr run): commit {commit[:7]}, host {host}, "
            f"simulate stage {wall / 60:.1f} min of wall; drawn by scripts/card_picture.py")


def draw(tables: list[list[list[str]]], note: str, out: Path) -> None:
    widths = ([44, 128], [64, 14, 78, 16])  # characters per column: the case, the checks
    line_in, pad_in, font = 0.16, 0.07, 8.5  # inches per text line and between rows; points
    blocks = [[[textwrap.fill(c, w[min(i, len(w) - 1)]) for i, c in enumerate(r)] for r in table]
              for table, w in zip(tables, widths)]
    rows_in = sum(max(c.count("\n") + 1 for c in r) * line_in + pad_in for b in blocks for r in b)
    height = rows_in + 0.45 + 0.25 * len(blocks) + 0.3
    fig = plt.figure(figsize=(12.5, height), dpi=110)
    inch = 1.0 / height
    fig.text(0.01, 1 - 0.1 * inch, "Summary", va="top", fontsize=14, weight="bold")
    y = 1 - 0.45 * inch
    for bi, rows in enumerate(blocks):
        w = widths[bi]
        for ri, r in enumerate(rows):
            x = 0.01
            for i, c in enumerate(r):
                color = {"PASS": "#1a7f37", "outside": "#b42318"}.get(c, "black")
                bold = (bi == 0 and i == 0) or (bi == 1 and ri == 0) or color != "black"
                fig.text(x, y, c, va="top", fontsize=font, weight="bold" if bold else "normal", color=color)
                x += 0.98 * w[min(i, len(w) - 1)] / sum(w)
            y -= (max(c.count("\n") + 1 for c in r) * line_in + pad_in) * inch
            fig.add_artist(plt.Line2D([0.01, 0.99], [y + 0.5 * pad_in * inch] * 2, lw=0.4, color="#bbb"))
        y -= 0.25 * inch
    fig.text(0.01, 0.08 * inch, note, fontsize=7, color="#555")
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
