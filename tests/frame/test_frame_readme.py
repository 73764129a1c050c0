"""README's config reference is generated from the schema; this keeps the two in step."""

from pathlib import Path

from tirerr_cli import config_doc


def test_readme_config_reference_matches_schema():
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    assert config_doc.block() in text, "README config reference is stale: run python -m tirerr_cli.config_doc --write"


def test_readme_shows_the_two_setup_commands():
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    assert "make test" in text and "make run" in text
