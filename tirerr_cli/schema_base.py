"""Shared pieces of the config schema: a strict base model and path handling."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Strict(BaseModel):
    """Every config section: unknown keys are errors, values are validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)


def drop_new_defaults(d: dict, defaults: dict) -> dict:
    """A section's dump without the keys added after studies were archived (studies/*/) while
    they hold the value that means "as before" (``defaults``: key -> that value). The dump is
    what a stage's inputs hash reads (config.section) and what an artefact stores, so every
    config that does not use a new key keeps the hash, and so the archived answer, it had
    (tests/frame/test_hash_neutral.py holds the paper study's archive to its configs); set to
    anything else, the key enters both as any key does. Used by each section's serializer."""
    def same(v, ref):
        return (list(v) == list(ref)) if isinstance(ref, tuple) and isinstance(v, (list, tuple)) else v == ref

    return {k: v for k, v in d.items() if not (k in defaults and same(v, defaults[k]))}


# Keys whose values are file paths: relative paths are resolved against the YAML file that
# names them (so a config and its data travel together), not against the working directory.
PATH_KEY_SUFFIXES = ("_csv", "_file")
PATH_KEYS = ("file",)


def is_path_key(key: str) -> bool:
    return key in PATH_KEYS or key.endswith(PATH_KEY_SUFFIXES)
