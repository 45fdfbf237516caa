"""The packaged defaults (`defaults.yml`), read once."""
from __future__ import annotations

from functools import lru_cache
from importlib import resources
from typing import Any

from safeio.yamlfile import parse_yaml


@lru_cache(maxsize=1)
def defaults() -> dict[str, dict[str, Any]]:
    text = resources.files("ann_core").joinpath("defaults.yml").read_text(encoding="utf-8")
    return parse_yaml(text, "ann_core/defaults.yml").data
