"""Atomic file writes: a temporary file in the same folder, then a rename.

A crash or an error half-way never leaves a half-written file behind, and an existing
file is replaced only by a complete new one.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

from safeio.errors import InputError


def write_bytes(path: str | Path, data: bytes) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        # mkstemp makes the file private (0600); give it the mode a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text(path: str | Path, text: str) -> Path:
    return write_bytes(path, text.encode("utf-8"))


def check_target(path: str | Path, what: str, suffix: str | None = None) -> Path:
    """Check, before any work, that `path` can be written as an output file: a file name
    (not empty, not a folder), with `suffix` if given, in a folder that exists or can be
    made and is writable.  Raises InputError naming the option `what`."""

    text = str(path)
    if not text.strip():
        raise InputError("an empty file name", file=what)
    path = Path(text)
    if path.is_dir() or text.endswith(("/", os.sep)):
        raise InputError("is a folder; give a file name", file=what, path=text)
    if suffix is not None and path.suffix.lower() != suffix:
        raise InputError(f"must end in {suffix}", file=what, path=text)
    try:                          # make the folder now and prove it takes a file
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path.parent):
            pass
    except OSError as err:
        raise InputError(f"cannot write there: {err.strerror or err}", file=what, path=text) from None
    return path


def check_folder(path: str | Path, what: str) -> Path:
    """Check, before any work, that `path` is a folder (there already or to be made) that
    takes files: its nearest existing parent is a folder a file can really be created in
    (as root, os.access says yes to /proc and read-only mounts).  Raises InputError naming
    the option `what`; makes nothing."""
    path = Path(path)
    if not str(path).strip():
        raise InputError("an empty folder name", file=what)
    if path.exists() and not path.is_dir():
        raise InputError("is a file; give a folder", file=what, path=str(path))
    parent = path.resolve()
    while not parent.exists():
        parent = parent.parent
    try:
        if not parent.is_dir():
            raise NotADirectoryError(f"{parent} is not a folder")
        with tempfile.TemporaryFile(dir=parent):
            pass
    except OSError as err:
        raise InputError(f"cannot write in {parent}: {err.strerror or err}", file=what, path=str(path)) from None
    return path
