"""Config schema of the `tyre` section (CONTRACT: Config; PHYSICS §2)."""

from __future__ import annotations

import re

from pydantic import Field, field_validator

from ..schema_base import Strict

SIZE_PATTERN = re.compile(r"^\s*(\d{3})\s*/\s*(\d{2})\s*[ZR]?R\s*(\d{2})\s*$", re.IGNORECASE)


class MeshCfg(Strict):
    circumferential_elements: int = Field(60, ge=12, le=2000)
    tread_layers: int = Field(2, ge=1, le=20)
    sidewall_layers: int = Field(1, ge=1, le=20)
    target_size_mm: float = Field(10.0, gt=0.5, le=100)
    section_file: str | None = None


class TyreCfg(Strict):
    size: str = "235/60R18"
    inflation_kpa: float = Field(200.0, ge=0, le=1500)
    rim_width_in: float | None = Field(None, gt=2, le=20)
    mesh: MeshCfg = MeshCfg()

    @field_validator("size")
    @classmethod
    def _size(cls, v: str) -> str:
        if not SIZE_PATTERN.match(v):
            raise ValueError(
                f"size '{v}' is not a tyre size designation; expected WWW/AARDD, e.g. 235/60R18"
            )
        return v
