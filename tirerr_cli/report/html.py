"""The run report: RUN/report/index.html with PNG figures beside it.

Each stage package may provide `report.py` with
    section(cfg, run_dir: Path, fig_dir: Path) -> Section | None
returning None when its artefact does not exist yet, so the report renders whatever exists.
"""

from __future__ import annotations

import html
import importlib
import logging
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from .. import __version__  # noqa: E402
from ..artefacts import PRODUCERS, check_artefact, damaged, exc_reason, write_text  # noqa: E402
from ..config import Config, to_yaml  # noqa: E402

log = logging.getLogger("tirerr")

# Order of the report: inputs, materials, mesh, road, simulation, results, verification.
SECTION_MODULES = (
    ".materials.report",
    ".mesh.report",
    ".sim.characterize_report",
    ".road.report",
    ".sim.report",
    ".post.report",
    ".report.verification",
)
# the artefact each section reads (a damaged one is named in the exit-2 message)
SECTION_ARTEFACT = {".materials.report": "materials.h5", ".mesh.report": "mesh.h5",
                    ".sim.characterize_report": "characterize.h5",
                    ".road.report": "road.h5", ".sim.report": "sim.h5", ".post.report": "results.h5"}


@dataclass
class Section:
    title: str
    html: str = ""  # body fragment (tables, paragraphs)
    figures: list[tuple[str, str]] = field(default_factory=list)  # (png file name, caption)


def table(headers: list[str], rows: list[list], fmt: str = "{:.4g}") -> str:
    """A small HTML table; floats formatted with `fmt`."""

    def cell(v):
        if isinstance(v, float):
            return fmt.format(v)
        return html.escape(str(v))

    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{cell(v)}</td>" for v in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


CSS = """
body{font-family:system-ui,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{margin-top:2em;border-bottom:1px solid #bbb}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.92em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}
th{background:#f0f0f0}td:first-child{text-align:left}figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:0.9em;color:#555}pre{background:#f6f6f6;padding:0.8em;overflow:auto;font-size:0.85em}
.pass{color:#070;font-weight:bold}.fail{color:#b00;font-weight:bold}\nsection.card{border:2px solid #444;border-radius:6px;padding:0 1em 0.6em;background:#fafafa}table.card th{text-align:left}
"""


def build_report(cfg: Config, run_dir: Path) -> Path:
    """Render RUN/report/ from the artefacts there are. The page and its figures are made in a
    temporary folder that replaces report/ only when complete: a report that fails (a damaged
    artefact: exit 2) leaves the run folder as it was."""
    run_dir = Path(run_dir)
    # the report reads every artefact there is: a damaged one is bad input (exit 2), not a traceback
    for name in PRODUCERS:
        if (run_dir / name).exists():
            check_artefact(run_dir / name)
    final = run_dir / "report"
    tmp = run_dir / f".report.tmp-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    try:
        _render(cfg, run_dir, tmp)
        old = run_dir / f".report.old-{os.getpid()}"
        if final.exists():
            os.replace(final, old)
        os.replace(tmp, final)
        shutil.rmtree(old, ignore_errors=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return final / "index.html"


def _render(cfg: Config, run_dir: Path, rep: Path) -> Path:
    sections: list[Section] = []
    for modname in SECTION_MODULES:
        try:
            mod = importlib.import_module(modname, "tirerr_cli")
        except ModuleNotFoundError as exc:
            if exc.name and exc.name.startswith("tirerr_cli"):
                continue
            raise
        try:
            got = mod.section(cfg, run_dir, rep)
        except (KeyError, OSError) as exc:  # what h5py raises for an object or block it cannot give
            raise damaged(run_dir / SECTION_ARTEFACT.get(modname, "?"), exc_reason(exc)) from None
        if got is None:
            continue
        sections.extend(got if isinstance(got, list) else [got])
    from .card import summary_card

    anchors = {s.title: _anchor(s.title, i) for i, s in enumerate(sections)}
    card = summary_card(cfg, run_dir, anchors)
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>tirerr report: {html.escape(cfg.name)}</title><style>{CSS}</style></head><body>",
        f"<h1>tirerr report: {html.escape(cfg.name)}</h1>",
        # the answer first: a user opening the report wants the result above everything else
        card or "",
        f"<p>tirerr {__version__}. Method: Wei, Olatunbosun &amp; Behroozi, "
        "<i>Simulation of tyre rolling resistance generated on uneven road</i>, Int. J. Vehicle "
        "Design 70(2), 2016. Run folder: <code>"
        f"{html.escape(str(run_dir.resolve()))}</code>.</p>",
    ]
    if sections:
        parts.append("<ul>" + "".join(f"<li><a href='#{anchors[s.title]}'>{html.escape(s.title)}</a></li>"
                                      for s in sections) + "</ul>")
    else:
        parts.append("<p>No stage artefacts yet in this run folder.</p>")
    for i, s in enumerate(sections):
        parts.append(f"<h2 id='{_anchor(s.title, i)}'>{html.escape(s.title)}</h2>{s.html}")
        for png, cap in s.figures:
            parts.append(
                f"<figure><img src='{html.escape(png)}' alt='{html.escape(cap)}'>"
                f"<figcaption>{html.escape(cap)}</figcaption></figure>"
            )
    parts.append(f"<h2>Inputs (resolved config)</h2><pre>{html.escape(to_yaml(cfg))}</pre>")
    parts.append("</body></html>")
    return write_text(rep / "index.html", "\n".join(parts))


def _anchor(title: str, i: int) -> str:
    """A stable id for a section (the first section of a title keeps the plain slug)."""
    slug = "".join(c if c.isalnum() else "-" for c in title.lower()).strip("-")
    return f"s{i}-{slug}"


def save_figure(fig, path: Path) -> str:
    """Save a matplotlib figure atomically as PNG; returns the file name for the page."""
    import matplotlib.pyplot as plt

    from ..artefacts import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    return Path(path).name
