"""Stage artefacts: one HDF5 file per stage, written atomically, stamped with provenance.

CONTRACT (Artefacts): every file carries attrs `tirerr_version`, `stage`, `created_utc`,
`inputs_sha256`, and the resolved config as the string dataset `/config_yaml`.
A file is written under a temporary name in the same folder and renamed into place only
when complete, so an interrupted or failed stage leaves no half-written artefact.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import json
import os
from pathlib import Path
from typing import Any, Iterator

import h5py
import numpy as np

from . import __version__


def _tmp_name(path: Path) -> Path:
    return path.with_name(f".{path.name}.tmp-{os.getpid()}")


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; rename it onto `path` only if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _tmp_name(path)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_text(path: str | Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def write_json(path: str | Path, data: Any) -> Path:
    return write_text(path, json.dumps(data, indent=2, default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


@contextlib.contextmanager
def open_artefact(
    path: str | Path, stage: str, inputs_sha256: str, config_yaml: str
) -> Iterator[h5py.File]:
    """Create a stage artefact atomically and stamp the contract attributes on it."""
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["tirerr_version"] = __version__
            f.attrs["stage"] = stage
            f.attrs["created_utc"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            f.attrs["inputs_sha256"] = inputs_sha256
            f.create_dataset("config_yaml", data=config_yaml, dtype=h5py.string_dtype())
            yield f


def stored_inputs_sha256(path: str | Path) -> str | None:
    """The inputs hash recorded in an existing artefact, or None if absent/unreadable."""
    path = Path(path)
    if not path.is_file():
        return None
    try:
        with h5py.File(path, "r") as f:
            v = f.attrs.get("inputs_sha256")
    except OSError:
        return None
    return None if v is None else str(v)


def file_sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def inputs_sha256(
    sections: dict[str, Any], files: list[str | Path] = (), upstream: list[str | Path] = ()
) -> str:
    """Hash exactly what a stage reads: its config sections (canonical JSON), the content of
    data files it loads, and the inputs hash of each upstream artefact (an artefact is a pure
    function of its inputs, so its hash stands for its content and survives a re-run)."""
    h = hashlib.sha256()
    h.update(f"tirerr {__version__}\n".encode())
    h.update(json.dumps(sections, sort_keys=True, default=_json_default).encode())
    for p in sorted(str(p) for p in files):
        h.update(f"\nfile {Path(p).name} ".encode())
        h.update(file_sha256(p).encode())
    for p in upstream:
        up = stored_inputs_sha256(p)
        h.update(f"\nupstream {Path(p).name} {up}".encode())
    return h.hexdigest()


def read_config_yaml(path: str | Path) -> str:
    with h5py.File(path, "r") as f:
        v = f["config_yaml"][()]
    return v.decode() if isinstance(v, bytes) else str(v)
