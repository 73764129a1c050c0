"""Checkpoints of a running simulation: the solver state plus the history so far, in one
.npz written atomically, so `tirerr simulate --resume` continues bit for bit."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from ..artefacts import atomic_path


def save(path: Path, state: dict[str, np.ndarray], history: dict[str, np.ndarray], meta: dict) -> None:
    arrays = {f"state/{k}": np.asarray(v) for k, v in state.items()}
    arrays.update({f"history/{k}": np.asarray(v) for k, v in history.items()})
    arrays["meta_json"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)


def load(path: Path) -> tuple[dict, dict, dict]:
    """The checkpoint's state, history and meta; a file that is not a whole checkpoint (cut
    short, another format, no phase) is one exit-2 message saying what to do."""
    from ..config import ConfigError

    try:
        with np.load(path, allow_pickle=False) as z:
            state = {k[6:]: z[k] for k in z.files if k.startswith("state/")}
            history = {k[8:]: z[k] for k in z.files if k.startswith("history/")}
            meta = json.loads(bytes(z["meta_json"]).decode())
        if "scal" not in state or "phase" not in meta:
            raise ValueError("no solver state or phase in it")
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, UnicodeDecodeError) as exc:
        raise ConfigError(
            f"{path} is damaged ({exc}): delete it and run `tirerr simulate CONFIG --force` "
            "(the simulation starts afresh)") from None
    return state, history, meta
