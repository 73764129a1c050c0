"""Checkpoints of a running simulation: the solver state plus the history so far, in one
.npz written atomically, so `tirerr simulate --resume` continues bit for bit."""

from __future__ import annotations

import json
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
    with np.load(path, allow_pickle=False) as z:
        state = {k[6:]: z[k] for k in z.files if k.startswith("state/")}
        history = {k[8:]: z[k] for k in z.files if k.startswith("history/")}
        meta = json.loads(bytes(z["meta_json"]).decode())
    return state, history, meta
