"""The documentation: the README's size and links, and the strict mkdocs build (issue 35)."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINK = re.compile(r"\]\(([^)\s]+)\)")


def local_links(text: str) -> list[str]:
    """The relative link targets of a Markdown text, anchors dropped (web links left out)."""
    out = []
    for target in LINK.findall(text):
        if re.match(r"^[a-z]+:", target) or target.startswith("#"):
            continue
        out.append(target.split("#", 1)[0])
    return out


def test_readme_is_short_and_its_links_resolve():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 250
    missing = [t for t in local_links(text) if not (ROOT / t).exists()]
    assert not missing, f"README links to missing files: {missing}"
    assert "docs/img/summary_card.png" in local_links(text)


def test_link_check_finds_a_missing_file():
    assert local_links("[a](docs/x.md#y) [b](https://e.org) [c](#top) ![d](img/p.png)") == [
        "docs/x.md", "img/p.png"]


@pytest.mark.skipif(importlib.util.find_spec("mkdocs") is None or importlib.util.find_spec("material") is None,
                    reason="mkdocs and mkdocs-material not installed (the dev extra has them)")
def test_mkdocs_builds_strictly(tmp_path):
    """`make docs`: a broken link, a missing anchor or a page left out of the nav fails."""
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                          cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "site" / "index.html").is_file()


def test_artefacts_page_names_every_artefact_and_what_readers_need():
    from tirerr_cli import artefacts

    text = (ROOT / "docs" / "reference" / "artefacts.md").read_text()
    missing = [f for f in artefacts.PRODUCERS if f"`{f}`" not in text]
    for need in (n for needs in artefacts.REQUIRED.values() for n in needs):
        name = need.lstrip("@").split("/")[-1]
        if not any(form in text for form in (f"`{name}`", f"/{name}`", f"/{name}/")):
            missing.append(need)
    assert not missing, f"docs/reference/artefacts.md does not name: {missing}"
