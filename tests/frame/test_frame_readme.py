"""The config reference page is generated from the schema; this keeps the two in step."""

from pathlib import Path

from tirerr_cli import config_doc

ROOT = Path(__file__).resolve().parents[2]


def test_config_reference_page_matches_schema():
    page = ROOT / "docs" / "reference" / "config.md"
    assert page == config_doc.PAGE
    assert page.read_text() == config_doc.reference(), (
        "docs/reference/config.md is stale: run python -m tirerr_cli.config_doc --write")


def test_config_reference_lists_every_key_with_its_comment():
    text = config_doc.reference()
    for key, *_ in config_doc.rows(config_doc.Config):
        assert f"| `{key}` |" in text
    # a key's meaning is the schema's comment (vehicle.rig has one above it)
    assert "quarter_car: the rim rides under the chassis" in text


def test_readme_shows_the_two_setup_commands():
    text = (ROOT / "README.md").read_text()
    assert "make test" in text and "make run" in text
