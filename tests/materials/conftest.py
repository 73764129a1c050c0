"""Fixtures of the materials tests."""

from __future__ import annotations

from pathlib import Path

import pytest
from materials_helpers import DATA


@pytest.fixture
def data_dir() -> Path:
    return DATA
