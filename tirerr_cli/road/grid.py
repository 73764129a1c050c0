"""Road height grids z(u, v): read from OpenCRG files (pycrg) or from a long-format CSV.

A grid is the road surface as heights in m above a flat datum on a regular (u, v) mesh:
u runs along the road and becomes the travel direction x, v runs across it (left positive,
as in OpenCRG) and becomes y. :func:`track_strip` cuts out the columns under the tyre and
:func:`resample_along` samples them at the positions the road profile needs.

How an OpenCRG file is read (:func:`read_crg`):

* Only the elevation grid is used: OpenCRG stores it relative to the reference line, and
  tirerr's road is a straight, level line along x, so that relative grid is the roughness the
  tyre rolls over. pycrg exposes the reference line per cross section in ``DataSet.grid()``
  (``CrgGrid.phi`` heading, ``x``/``y`` position, ``slope``, ``bank``, ``ref_z``) and the
  header values in ``DataSet.header.road`` (``reference_line_start_phi`` etc.); curvature
  is the heading change per u (``ContactPoint.uv_to_pk``), closed tracks are reported by
  ``closed_track_data()``.
* Curved reference line: read on its (u, v) grid, with one warning. The tyre rolls along u,
  so the heights are taken as OpenCRG stores them, per cross section at (u, v), and u becomes
  the straight x of tirerr's road: the roughness is the file's, the road's curvature (the
  heading change, HEADING_TOL_RAD or more over the file's length, and so every closed track)
  is not simulated, and the warning says by how much the line turns. A straight line at any
  constant heading needs no warning: u is the distance along it.
* Slope and banking: not applied. A grade or a bank is not roughness and the tyre model's
  road is level, so heights are the grid alone, without ``ref_z + bank * v``; a file with a
  non-zero slope or banking gets one warning on the ``tirerr`` logger per read.
* The file's own modifiers ($ROAD_CRG_MODS, or OpenCRG's defaults when it has none) are
  applied as OpenCRG does (e.g. ``scale_z_grid``), except NaN handling: the default would
  silently fill missing heights with the last valid value, so the grid is opened with
  modifiers held back and the NaN mode set to keep NaN (``nan_mode=None``) or to the OpenCRG
  mode asked for (NAN_MODES). NaN is returned as NaN: the road decides where a missing
  height matters (:mod:`.surface_roads`, the tyre's band). The defaults otherwise only move
  the reference line, which the grid does not depend on.
* Units: OpenCRG's loader ignores the unit strings of the channel definitions, so a file
  declaring its u or long sections in anything but m is refused rather than misread.
* Precision: OpenCRG keeps elevations in single precision whatever the file format (KDBI
  included); the grid is returned as float64 holding those float32 values exactly.
* pycrg's messages (loader statistics, warnings) are routed away from stderr while a file is
  read (``pycrg.set_message_callback``, restored to pycrg's default afterwards): warnings go to
  the ``tirerr`` logger at debug level, and the reason for a failed load into the error line.
"""

from __future__ import annotations

import logging
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import ConfigError

log = logging.getLogger("tirerr")

CSV_HEADER = ("x_m", "y_m", "z_m")
UNIFORM_RTOL = 1e-9  # relative tolerance on the spacing of grid coordinates
HEADING_TOL_RAD = 1e-3  # largest heading change over a CRG file's length taken as straight
# OpenCRG's grid NaN modes (crgLoaderHandleNaNs; pycrg.constants), by their road.crg.nan_mode names
NAN_MODES = ("keep_last", "set_zero")
PIP_HINT = "pip install 'tirerr[crg]' (or pip install pycrg)"
_MAX_MESSAGE = 200  # characters of pycrg's reason in an error line


@dataclass(frozen=True, eq=False)
class RoadGrid:
    """Road heights on a regular grid.

    The arrays are float64 copies, made read-only so that a frozen grid really cannot change
    under a caller that keeps a reference. Bad shapes raise ValueError: the readers check user
    data (and raise ConfigError) before building a grid, so this only catches program errors.
    """

    u_m: np.ndarray  # (nu,) along the reference line, strictly increasing, uniform
    v_m: np.ndarray  # (nv,) lateral (left positive), strictly increasing, uniform
    z_m: np.ndarray  # (nu, nv) heights above the datum; NaN where a file has no data
    source: str  # where it came from, e.g. "crg: PATH" or "csv: PATH"

    def __post_init__(self) -> None:
        u = _frozen_array(self.u_m)
        v = _frozen_array(self.v_m)
        z = _frozen_array(self.z_m)
        for name, a in (("u_m", u), ("v_m", v)):
            if a.ndim != 1 or a.size < 2:
                raise ValueError(
                    f"RoadGrid.{name} must be 1-D with at least 2 values, got {a.shape}"
                )
            if not _uniform_step(a):
                raise ValueError(f"RoadGrid.{name} must be strictly increasing and uniform")
        if z.shape != (u.size, v.size):
            raise ValueError(f"RoadGrid.z_m must have shape {(u.size, v.size)}, got {z.shape}")
        object.__setattr__(self, "u_m", u)
        object.__setattr__(self, "v_m", v)
        object.__setattr__(self, "z_m", z)

    @property
    def du_m(self) -> float:
        return float((self.u_m[-1] - self.u_m[0]) / (self.u_m.size - 1))

    @property
    def dv_m(self) -> float:
        return float((self.v_m[-1] - self.v_m[0]) / (self.v_m.size - 1))

    @property
    def length_m(self) -> float:
        return float(self.u_m[-1] - self.u_m[0])


def _frozen_array(a) -> np.ndarray:
    out = np.array(a, dtype=np.float64)  # always a copy
    out.setflags(write=False)
    return out


def _uniform_step(a: np.ndarray) -> bool:
    """Strictly increasing with every step equal to the mean step to UNIFORM_RTOL."""
    d = np.diff(a)
    if not np.all(d > 0):
        return False
    step = (a[-1] - a[0]) / (a.size - 1)
    return bool(np.max(np.abs(d - step)) <= UNIFORM_RTOL * step)


def _first_irregular_step(a: np.ndarray) -> int:
    """Index i of the first value a[i] whose step from a[i - 1] is off the first step (or,
    failing that, off the mean step), to point the user at the value that breaks the grid."""
    d = np.diff(a)
    for step in (d[0], (a[-1] - a[0]) / (a.size - 1)):
        off = np.flatnonzero(np.abs(d - step) > UNIFORM_RTOL * step)
        if off.size:
            return int(off[0]) + 1
    return 1


# --- OpenCRG ------------------------------------------------------------------------------


def _clean(text: str) -> str:
    """One printable line (OpenCRG quotes the bytes of garbage lines in its messages)."""
    text = "".join(ch if ch.isprintable() else " " for ch in text)
    text = " ".join(text.split())
    return text if len(text) <= _MAX_MESSAGE else text[: _MAX_MESSAGE - 3] + "..."


def _reason(exc: BaseException) -> str:
    """Why pycrg could not load a file, in a few words."""
    if isinstance(exc, FileNotFoundError):
        return "file not found"
    if isinstance(exc, IsADirectoryError):
        return "it is a directory"
    if isinstance(exc, OSError):
        return _clean(exc.strerror or str(exc))
    messages = [
        (level, text.strip())
        for level, text in getattr(exc, "messages", ())
        if text.strip()
        and not text.startswith("crgDataSetRelease:")
        and not text.startswith("parseFileHeader: ignoring line")
    ]
    # FATAL messages say why; OpenCRG reports some failures only as notices (level 3).
    chosen = [t for lv, t in messages if lv <= 1][-2:] or [t for lv, t in messages if lv <= 3][-1:]
    return _clean("; ".join(chosen)) if chosen else _clean(str(exc))


def _import_pycrg():
    try:
        import pycrg
    except ImportError:
        raise ConfigError(
            f"road.profile: crg needs the optional package pycrg: {PIP_HINT}"
        ) from None
    return pycrg


def read_crg(path: str | os.PathLike, nan_mode: str | None = None, warn: bool = True) -> RoadGrid:
    """The elevation grid of an OpenCRG file (any of its formats) as a RoadGrid in m, NaN
    where the file has no height, or filled by OpenCRG's own grid NaN mode `nan_mode`
    (one of NAN_MODES; OpenCRG's grid_nan_offset stays at its default, 0). `warn=False` leaves
    out the warnings on curvature, slope and banking (a second read of the same file).

    See the module docstring for what is taken from the file and what is refused.
    """
    pycrg = _import_pycrg()
    from pycrg import constants as crg_c

    if nan_mode is not None and nan_mode not in NAN_MODES:
        raise ValueError(f"nan_mode must be None or one of {NAN_MODES}, got {nan_mode!r}")
    mode = {None: crg_c.GRID_NAN_KEEP, "keep_last": crg_c.GRID_NAN_KEEP_LAST,
            "set_zero": crg_c.GRID_NAN_SET_ZERO}[nan_mode]
    path = Path(path)
    where = f"road.file {path}"
    warnings: list[str] = []

    def collect(level: int, text: str) -> None:
        if level <= crg_c.MSG_LEVEL_WARN and text.strip():
            warnings.append(_clean(text))

    pycrg.set_message_callback(collect)
    try:
        try:
            with pycrg.DataSet.open(path, apply_modifiers=False) as ds:
                ds.modifier_set_int(crg_c.MOD_GRID_NAN_MODE, mode)
                ds.modifiers_apply()
                g = ds.grid()
                header = ds.header
        except (OSError, pycrg.OpenCRGError) as exc:
            raise ConfigError(
                f"{where}: pycrg cannot read it as an OpenCRG file ({_reason(exc)})"
            ) from None
    finally:
        pycrg.clear_message_callback()
    for text in warnings:
        log.debug("pycrg (%s): %s", path, text)

    for ch in header.channels:
        name = ch.name.lower()
        if (ch.kind == "U" or name.startswith("long section")) and ch.unit.lower() not in ("m", ""):
            raise ConfigError(
                f"{where}: channel '{ch.name}' is in {ch.unit!r}; tirerr reads OpenCRG lengths "
                "and elevations in m only"
            )

    u, v = np.asarray(g.u, dtype=float), np.asarray(g.v, dtype=float)
    z = np.asarray(g.z, dtype=np.float64)
    if u.size < 2 or v.size < 2:
        raise ConfigError(
            f"{where}: the grid has {u.size} × {v.size} points (u × v); "
            "tirerr needs at least 2 × 2"
        )
    if not _uniform_step(v):
        raise ConfigError(
            f"{where}: its long sections are not uniformly spaced in v (v = {_span(v)} m at "
            f"{v.size} positions); tirerr needs a regular grid: resample it to a constant "
            "long_section_v_increment"
        )
    if not _uniform_step(u):  # pycrg builds u from the increment, so only a broken file
        raise ConfigError(f"{where}: its cross sections are not uniformly spaced in u")

    if warn:
        _warn_curved(g, where)

    slope = np.asarray(g.slope, dtype=float)
    bank = np.asarray(g.bank, dtype=float)
    max_slope = float(np.nanmax(np.abs(slope), initial=0.0))
    max_bank = float(np.nanmax(np.abs(bank), initial=0.0))
    tilts = [
        f"a {name} of up to {100 * value:.4g} %"
        for name, value in (("slope", max_slope), ("banking", max_bank))
        if value > 0
    ]
    if tilts and warn:
        log.warning(
            "%s: the reference line has %s; tirerr ignores it (the tyre's road is level: "
            "heights are the grid's elevations relative to the reference line, a grade or bank "
            "is not roughness)",
            where,
            " and ".join(tilts),
        )
    return RoadGrid(u, v, z, f"crg: {path}")


def _span(a: np.ndarray) -> str:
    return f"{a[0]:.6g}..{a[-1]:.6g}"


def _warn_curved(g, where: str) -> None:
    """One warning when the reference line's heading changes by more than HEADING_TOL_RAD:
    the heights are read on the (u, v) grid, the curvature is not simulated."""
    phi = np.asarray(g.phi, dtype=float)
    ok = np.isfinite(phi)
    if ok.sum() < 2:
        return
    phi = np.unwrap(phi[ok])
    turn = float(phi.max() - phi.min())
    if turn <= HEADING_TOL_RAD:
        return
    x, y = np.asarray(g.x, dtype=float), np.asarray(g.y, dtype=float)
    cx, cy = x[-1] - x[0], y[-1] - y[0]
    chord = math.hypot(cx, cy)
    if chord > 0:
        off = float(np.max(np.abs((x - x[0]) * cy - (y - y[0]) * cx)) / chord)
        leaves = f", leaving the straight line from its start to its end by up to {off * 1e3:.4g} mm"
    else:  # a closed track ends where it starts
        leaves = ", ending where it starts (a closed track)"
    log.warning(
        "%s: the reference line is curved (its heading changes by %.4g rad, %.3g°, over u = %s m%s); "
        "tirerr reads the heights on the file's (u, v) grid and rolls the tyre straight along u: "
        "the road's roughness is simulated, its curvature is not",
        where, turn, math.degrees(turn), _span(np.asarray(g.u)), leaves,
    )


# --- CSV ------------------------------------------------------------------------------------


def read_grid_csv(path: str | os.PathLike) -> RoadGrid:
    """A grid from a long-format CSV: header `x_m,y_m,z_m`, one row per grid point in any
    order, `#` comment lines and blank lines allowed. The rows must give every pair of the
    distinct x and distinct y values exactly once, each uniformly spaced (to 1e-9 relative).
    x becomes u, y becomes v. Errors name file:line where a line is at fault."""
    from .csv_rows import numeric_rows

    path = Path(path)
    where = f"road.file {path}"
    points: dict[tuple[float, float], tuple[float, int]] = {}  # (x, y) -> (z, line)
    first_line_x: dict[float, int] = {}
    first_line_y: dict[float, int] = {}
    what = f"a CSV with header {','.join(CSV_HEADER)} (one row per grid point)"
    for i, (xv, yv, zv) in numeric_rows(path, CSV_HEADER, what):
        key = (xv, yv)
        if key in points:
            raise ConfigError(
                f"{where}:{i}: the point x = {xv!r}, y = {yv!r} m is given twice "
                f"(first on line {points[key][1]}); give each grid point once"
            )
        points[key] = (zv, i)
        first_line_x.setdefault(xv, i)
        first_line_y.setdefault(yv, i)

    xs = np.array(sorted(first_line_x))
    ys = np.array(sorted(first_line_y))
    if xs.size < 2 or ys.size < 2:
        raise ConfigError(
            f"{where}: the points have {xs.size} distinct x and {ys.size} distinct y values; "
            "a grid needs at least 2 of each"
        )
    n_full = xs.size * ys.size
    if len(points) != n_full:
        missing = next((x, y) for x in xs.tolist() for y in ys.tolist() if (x, y) not in points)
        raise ConfigError(
            f"{where}: the points do not form a full grid: {n_full - len(points)} of the "
            f"{xs.size} × {ys.size} = {n_full} (x, y) pairs are missing, the first x = "
            f"{missing[0]!r}, y = {missing[1]!r} m; give one row for every pair of the distinct "
            "x and y values"
        )
    for name, vals, first in (("x_m", xs, first_line_x), ("y_m", ys, first_line_y)):
        if not _uniform_step(vals):
            k = _first_irregular_step(vals)
            a, b = float(vals[k - 1]), float(vals[k])
            raise ConfigError(
                f"{where}:{first[b]}: {name} = {b!r} is {b - a:.6g} m after {a!r}, but the "
                f"{name} values must be uniformly spaced (the first step is "
                f"{float(vals[1] - vals[0]):.6g} m; steps must agree to {UNIFORM_RTOL:g} relative)"
            )

    ix = {x: j for j, x in enumerate(xs.tolist())}
    iy = {y: j for j, y in enumerate(ys.tolist())}
    z = np.empty((xs.size, ys.size))
    for (xv, yv), (zv, _line) in points.items():
        z[ix[xv], iy[yv]] = zv
    return RoadGrid(xs, ys, z, f"csv: {path}")


def write_grid_csv(path: str | os.PathLike, grid: RoadGrid) -> None:
    """Write `grid` in the long format of read_grid_csv. Values are written with repr() of
    Python floats (shortest round-trip text), so reading the file back gives bit-identical
    arrays."""
    u, v, z = grid.u_m.tolist(), grid.v_m.tolist(), grid.z_m.tolist()
    rows = [
        "# road height grid: z_m above the datum at x_m along, y_m across (left +); "
        f"from {grid.source}",
        ",".join(CSV_HEADER),
    ]
    for i, uv in enumerate(u):
        ur, zi = repr(uv), z[i]
        rows.extend(f"{ur},{vv!r},{zi[j]!r}" for j, vv in enumerate(v))
    Path(path).write_text("\n".join(rows) + "\n")


# --- use ------------------------------------------------------------------------------------


def track_strip(
    grid: RoadGrid, lateral_offset_m: float, half_width_m: float, where: str,
    offset_key: str | None = "road.crg.lateral_offset_m",
) -> RoadGrid:
    """The columns under a tyre whose centre runs at v = lateral_offset_m.

    With y = v - lateral_offset_m, keeps the columns that cover y in [-half_width_m,
    +half_width_m] (the last column at or below -half_width_m to the first at or above
    +half_width_m) plus one more beyond each side where the grid has it, so interpolation
    (and any contact search slightly past the edge) never runs off the strip. The result's
    v_m is y. A grid narrower than that interval raises ConfigError naming `where`.
    """
    if not half_width_m >= 0:
        raise ValueError(f"half_width_m must be >= 0, got {half_width_m!r}")
    o, hw = float(lateral_offset_m), float(half_width_m)
    v = grid.v_m
    tol = UNIFORM_RTOL * grid.dv_m
    lo, hi = o - hw, o + hw
    if v[0] > lo + tol or v[-1] < hi - tol:
        if offset_key is None:  # a grid CSV: the wheel runs on its y = 0
            raise ConfigError(
                f"{where}: the grid spans y = {_span(v)} m, the tyre on its track y = 0 needs "
                f"y = {lo:.6g}..{hi:.6g} m (the tyre's width {2 * hw:.6g} m); give a wider grid")
        raise ConfigError(
            f"{where}: the grid spans v = {_span(v)} m, the tyre at {offset_key} = "
            f"{o:g} needs v = {lo:.6g}..{hi:.6g} m (the tyre's width {2 * hw:.6g} m centred on "
            f"the offset); move {offset_key} or give a wider grid"
        )
    y = v - o
    i0 = int(np.flatnonzero(y <= -hw + tol)[-1])
    i1 = int(np.flatnonzero(y >= hw - tol)[0])
    i0, i1 = max(i0 - 1, 0), min(i1 + 1, v.size - 1)
    return RoadGrid(grid.u_m, y[i0 : i1 + 1], grid.z_m[:, i0 : i1 + 1], grid.source)


def resample_along(grid: RoadGrid, xi_m) -> np.ndarray:
    """Heights at along-road positions xi_m (measured from the grid's first u), for every
    column, linear in u: shape (len(xi_m), nv). Positions before the start or past the end
    take the end values (the caller checks that the grid is long enough)."""
    xi = np.asarray(xi_m, dtype=float).reshape(-1)
    nu = grid.u_m.size
    s = xi / grid.du_m
    i = np.clip(np.floor(s), 0, nu - 2).astype(np.intp)
    t = np.clip(s - i, 0.0, 1.0)[:, None]
    # (1 - t) z0 + t z1 rather than z0 + t (z1 - z0): exact at t = 0 and t = 1, so the clamped
    # ends and the grid's own positions return the stored heights
    return (1.0 - t) * grid.z_m[i] + t * grid.z_m[i + 1]


# --- what of a measured grid a road may use -----------------------------------------------

# A height above this is no road surface anywhere (the highest roads are below 6 km; OpenCRG
# stores heights relative to the reference line, usually within metres): it is a misread value,
# e.g. a float32 read out of step (near ±3.4e38, FLT_MAX, from NaN's bit pattern shifted).
MAX_HEIGHT_M = 1e4
# A step between two neighbouring grid heights (along u or v) above this is no surface a tyre
# rolls over (a kerb is 0.10-0.15 m, the tyre's section height about 0.14 m): a damaged file,
# e.g. a binary one whose records slipped by a byte, which gives small-looking heights such as
# 1e-35 m next to 2 m ones.
MAX_STEP_M = 0.3
DAMAGED_HINT = ("a binary OpenCRG file passed through a line-ending conversion reads like this "
                "(docs/howto/opencrg.md)")


def crop_along(grid: RoadGrid, length_m: float) -> RoadGrid:
    """The cross sections from the grid's first u to the first at or past u0 + length_m (all of
    them if the grid is shorter): what a road of that length interpolates between."""
    n = min(grid.u_m.size, max(2, math.ceil(length_m / grid.du_m - 1e-9) + 1))
    return RoadGrid(grid.u_m[:n], grid.v_m, grid.z_m[:n], grid.source)


def band_columns(grid: RoadGrid, half_width_m: float) -> np.ndarray:
    """Columns of a strip (v_m = y about the track centre) with |y| <= half_width_m, plus the
    column either side that a bilinear read at ±half_width_m also touches."""
    tol = UNIFORM_RTOL * grid.dv_m
    inside = np.abs(grid.v_m) <= half_width_m + tol
    idx = np.flatnonzero(inside)
    if idx.size == 0:  # a band narrower than one column: the two columns around y = 0
        j = int(np.clip(np.searchsorted(grid.v_m, 0.0) - 1, 0, grid.v_m.size - 2))
        return np.array([j, j + 1])
    lo = idx[0] - (1 if grid.v_m[idx[0]] > -half_width_m + tol and idx[0] > 0 else 0)
    hi = idx[-1] + (1 if grid.v_m[idx[-1]] < half_width_m - tol and idx[-1] < grid.v_m.size - 1 else 0)
    return np.arange(lo, hi + 1)


def fill_nearest_along_v(z_m: np.ndarray) -> np.ndarray:
    """NaN heights replaced by the nearest finite height of the same cross section (row), the
    one at lower v on a tie; a row with no finite height stays NaN. A copy."""
    z = np.array(z_m, dtype=float)
    bad = np.isnan(z)
    if not bad.any():
        return z
    nv = z.shape[1]
    j = np.broadcast_to(np.arange(nv), z.shape)
    left = np.maximum.accumulate(np.where(bad, -1, j), axis=1)  # last finite at or before j
    right = np.minimum.accumulate(np.where(bad, nv, j)[:, ::-1], axis=1)[:, ::-1]
    d_left = np.where(left >= 0, j - left, nv + 1)
    d_right = np.where(right < nv, right - j, nv + 1)
    pick = np.clip(np.where(d_left <= d_right, left, right), 0, nv - 1)
    rows = np.arange(z.shape[0])[:, None]
    z[bad] = z[rows, pick][bad]
    return z


def coord(x_m: float) -> str:
    """A grid coordinate for a message: to the nm, so the rounding of v_right + j dv
    (-2.8e-17 for 0) does not show."""
    return f"{round(float(x_m), 9) + 0.0:.6g}"


def place(grid: RoadGrid, i: int, j: int, v_offset_m: float = 0.0) -> str:
    """'u = .. m, v = .. m' of grid point (i, j) in the file's coordinates."""
    return f"u = {coord(grid.u_m[i])} m, v = {coord(grid.v_m[j] + v_offset_m)} m"


def check_heights(grid: RoadGrid, where: str, v_offset_m: float = 0.0) -> None:
    """Refuse heights no road has: ±inf or |z| > MAX_HEIGHT_M (NaN, missing data, is the band
    rule's: :mod:`.surface_roads`), with their count and first place (u and v in the file's
    coordinates: the strip's v_m plus v_offset_m)."""
    z = grid.z_m
    bad = np.abs(z) > MAX_HEIGHT_M  # ±inf included, NaN not
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        raise ConfigError(
            f"{where}: {int(bad.sum())} of the {z.size} heights under the tyre are not road heights "
            f"(|z| > {MAX_HEIGHT_M:g} m), the first {z[i, j]:.6g} m at "
            f"{place(grid, i, j, v_offset_m)}; {DAMAGED_HINT}")


def check_steps(grid: RoadGrid, where: str, v_offset_m: float = 0.0) -> None:
    """Refuse steps of more than MAX_STEP_M between neighbouring grid points (along u or v),
    with their count and the first (in u, then v)."""
    z = grid.z_m
    du, dv = np.abs(np.diff(z, axis=0)), np.abs(np.diff(z, axis=1))
    n = int((du > MAX_STEP_M).sum() + (dv > MAX_STEP_M).sum())
    if n:
        firsts = [(int(a), int(b), d, (1, 0)) for d, (a, b) in
                  ((du, w[0]) for w in [np.argwhere(du > MAX_STEP_M)] if w.size)]
        firsts += [(int(a), int(b), d, (0, 1)) for d, (a, b) in
                   ((dv, w[0]) for w in [np.argwhere(dv > MAX_STEP_M)] if w.size)]
        i, j, d, (si, sj) = min(firsts, key=lambda t: (t[0], t[1]))
        raise ConfigError(
            f"{where}: {n} steps of more than {MAX_STEP_M:g} m between neighbouring heights under "
            f"the tyre, the first {d[i, j]:.4g} m from {z[i, j]:.6g} m at "
            f"{place(grid, i, j, v_offset_m)} to {z[i + si, j + sj]:.6g} m at "
            f"{place(grid, i + si, j + sj, v_offset_m)}; no tyre rolls over that, {DAMAGED_HINT}")
