"""Readers for material test data, validated line by line (CONTRACT: material test data CSVs).

- Hyperelastic tests: header `stretch,nominal_stress_mpa` or `strain,nominal_stress_mpa`
  (engineering strain, stretch = 1 + strain); stretch > 0 and strictly increasing.
- Stress relaxation: header `time_s,normalized_stress`; time ≥ 0 and strictly increasing,
  0 < normalized stress ≤ 1 (the Prony series P 2 starts at g_R(0) = 1 and only relaxes).

Lines starting with `#` are comments; blank lines are skipped. Every problem raises
ConfigError("<file>:<line>: what is wrong; what is allowed") so the CLI exits 2 with the
place to look.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import ConfigError


@dataclass(frozen=True)
class Curve:
    """A hyperelastic test: stretch λ and nominal stress P in MPa."""

    mode: str
    stretch: np.ndarray
    stress_mpa: np.ndarray
    path: Path | None
    header: str  # comment lines, for provenance


@dataclass(frozen=True)
class Relaxation:
    """A stress-relaxation test: time in s and stress normalised by the instantaneous value."""

    time_s: np.ndarray
    g: np.ndarray
    path: Path | None
    header: str


def _read_table(path: str | Path, headers: list[tuple[str, ...]]) -> tuple[str, np.ndarray, list[int], str]:
    """Return (first column name, data (n, columns), source line numbers, comment text)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: data file not found")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read data file ({exc})") from None
    allowed = " or ".join(",".join(h) for h in headers)
    comments: list[str] = []
    header = None
    rows: list[list[float]] = []
    linenos: list[int] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            comments.append(line.lstrip("#").strip())
            continue
        cells = [c.strip() for c in line.split(",")]
        if header is None:
            names = tuple(c.lower() for c in cells)
            if names not in headers:
                raise ConfigError(
                    f"{path}:{no}: header '{line}' does not name the expected columns; allowed: {allowed}"
                )
            header = names
            continue
        if len(cells) != len(header):
            raise ConfigError(
                f"{path}:{no}: expected {len(header)} comma-separated values ({','.join(header)}), got {len(cells)}"
            )
        vals = []
        for c, name in zip(cells, header):
            try:
                v = float(c)
            except ValueError:
                raise ConfigError(f"{path}:{no}: {name} '{c}' is not a number") from None
            if not math.isfinite(v):
                raise ConfigError(f"{path}:{no}: {name} is {c}; allowed: finite numbers")
            vals.append(v)
        rows.append(vals)
        linenos.append(no)
    if header is None:
        raise ConfigError(f"{path}: no header line; expected {allowed}")
    return header[0], np.asarray(rows, dtype=float).reshape(-1, len(header)), linenos, "\n".join(comments)


def read_curve(path: str | Path, mode: str, min_points: int = 3) -> Curve:
    """A uniaxial / equibiaxial / pure-shear test (stretch or strain vs nominal stress in MPa)."""
    first, data, lines, header = _read_table(
        path, [("stretch", "nominal_stress_mpa"), ("strain", "nominal_stress_mpa")]
    )
    path = Path(path)
    lam = data[:, 0] + (1.0 if first == "strain" else 0.0)
    for i, v in enumerate(lam):
        if v <= 0:
            raise ConfigError(
                f"{path}:{lines[i]}: {first} {data[i, 0]:g} gives stretch {v:g}; allowed: stretch > 0 (strain > -1)"
            )
        if i and v <= lam[i - 1]:
            raise ConfigError(
                f"{path}:{lines[i]}: {first} {data[i, 0]:g} does not increase (previous {data[i - 1, 0]:g} "
                f"on line {lines[i - 1]}); allowed: strictly increasing {first}"
            )
    informative = int(np.sum(np.abs(lam - 1.0) > 1e-12))
    if informative < min_points:
        raise ConfigError(
            f"{path}: {informative} data point(s) away from the undeformed state; at least {min_points} needed"
        )
    return Curve(mode, lam, data[:, 1].copy(), path, header)


def read_relaxation(path: str | Path, min_points: int = 5) -> Relaxation:
    """A stress-relaxation test: time_s ≥ 0 increasing, 0 < normalized_stress ≤ 1."""
    _, data, lines, header = _read_table(path, [("time_s", "normalized_stress")])
    path = Path(path)
    t, g = data[:, 0], data[:, 1]
    for i in range(len(t)):
        if t[i] < 0:
            raise ConfigError(f"{path}:{lines[i]}: time_s {t[i]:g} is negative; allowed: time_s >= 0")
        if i and t[i] <= t[i - 1]:
            raise ConfigError(
                f"{path}:{lines[i]}: time_s {t[i]:g} does not increase (previous {t[i - 1]:g} "
                f"on line {lines[i - 1]}); allowed: strictly increasing time"
            )
        if not (0.0 < g[i] <= 1.0):
            raise ConfigError(
                f"{path}:{lines[i]}: normalized_stress {g[i]:g} is outside (0, 1]; the stress is "
                "normalised by its instantaneous value, so allowed: 0 < normalized_stress <= 1"
            )
    if len(t) < min_points:
        raise ConfigError(f"{path}: {len(t)} data point(s); at least {min_points} needed")
    return Relaxation(t.copy(), g.copy(), path, header)
