"""Where the workspace's files are, from any test folder: the repository's root, and a
package's own folder (where its data files lie, in any layout)."""
from __future__ import annotations

from importlib import resources
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def package_dir(name: str) -> Path:
    """The folder of the Python package `name` (`package_dir("ann_core") / "cases"`)."""
    return Path(str(resources.files(name)))
