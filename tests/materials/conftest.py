"""Fixtures of the materials tests."""

from __future__ import annotations

from pathlib import Path

import pytest
from materials_helpers import DATA

# tirerr_cli sets OPENBLAS_NUM_THREADS=1 when it is imported before numpy: on a loaded 2-core
# host a threaded OpenBLAS spins, and the DMA fits' small QR factorisations run 100x slower
import tirerr_cli  # noqa: F401,I001


@pytest.fixture
def data_dir() -> Path:
    return DATA
