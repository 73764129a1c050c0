"""Every verification case of tirerr_cli.solver.verify must PASS (the same rows that
`tirerr verify` prints)."""

import pytest

from tirerr_cli.solver import verify


@pytest.mark.parametrize("name", list(verify.CASES))
def test_case_passes(name):
    row = verify.run_cases([name])[0]
    assert row["status"] == "PASS", verify.format_table([row])


def test_table_format_and_unknown_case():
    rows = [verify._row("x", "ref", "1", "1", 0.0, 1.0)]
    assert "1/1 PASS" in verify.format_table(rows)
    with pytest.raises(KeyError):
        verify.run_cases(["no_such_case"])
