"""Fixtures of the road tests: the tirerr logger's records, and the check of a one-line
exit-2 message."""

import logging

import pytest


@pytest.fixture
def tirerr_log():
    """Records of the tirerr logger, whatever earlier tests did to its propagation."""
    records: list[logging.LogRecord] = []

    class Keep(logging.Handler):
        def emit(self, record):
            records.append(record)

    logger = logging.getLogger("tirerr")
    h, old = Keep(level=logging.DEBUG), logger.level
    logger.addHandler(h)
    logger.setLevel(logging.DEBUG)
    yield records
    logger.removeHandler(h)
    logger.setLevel(old)


def _one_line_exit_2(res, *parts):
    assert res.exit_code == 2, res.output
    out = " ".join(res.output.split())
    assert "Traceback" not in res.output
    for p in parts:
        assert p in out, (p, out)
    return out


@pytest.fixture
def one_line_exit_2():
    """check(result, *parts): a CLI result that exited 2 with one message holding every part;
    returns the output on one line."""
    return _one_line_exit_2
