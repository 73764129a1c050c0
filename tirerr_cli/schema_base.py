"""Shared pieces of the config schema: a strict base model and path handling."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Strict(BaseModel):
    """Every config section: unknown keys are errors, values are validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)


# Keys whose values are file paths: relative paths are resolved against the YAML file that
# names them (so a config and its data travel together), not against the working directory.
PATH_KEY_SUFFIXES = ("_csv", "_file")
PATH_KEYS = ("file",)


def is_path_key(key: str) -> bool:
    return key in PATH_KEYS or key.endswith(PATH_KEY_SUFFIXES)
