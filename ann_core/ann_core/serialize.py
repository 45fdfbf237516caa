"""Saving and loading trained networks: versioned, human-readable YAML, no pickle.

A network file is a script with every setting written out, plus the trained state:

    format: ann_core-network
    version: 1
    meta: {case: ..., script: ..., seed: ..., trained_epochs: ...}
    order: [...]
    layers: {name: {every layer setting}}
    links:  {name: {every link setting, weights: matrix, mask: matrix or absent}}

so it loads back with no script, and a loaded network can keep training.  Weights are
written with Python's shortest round-trip float repr, so load(save(net)) is bit-exact.
Writes go to a temporary file in the same folder, then `os.replace`: a crash or a bad
value never leaves a half-written network behind.
"""
from __future__ import annotations

import copy
import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ann_core.network import Ann
from ann_core.script import parse_script
from safeio import atomic
from safeio import fields as F
from safeio.errors import InputError
from safeio.yamlfile import read_yaml

FORMAT = "ann_core-network"
VERSION = 1


def to_document(net: Ann, meta: dict[str, Any] | None = None) -> dict[str, Any]:
    spec = net.spec
    layers = {}
    for name in spec.order:
        d = dataclasses.asdict(spec.layers[name])
        d.pop("name")
        layers[name] = d
    links = {}
    for name, link in net.links.items():
        d = dataclasses.asdict(link.spec)
        for key in ("name", "mask", "weights"):
            d.pop(key)
        if d["arcs"] is not None:
            d["arcs"] = [["bias" if a == -1 else a, b, w] for a, b, w in d["arcs"]]
        d["weights"] = [[float(w) for w in row] for row in link.W]
        if link.mask is not None:
            d["mask"] = [[int(m) for m in row] for row in link.mask]
        links[name] = d
    return {"format": FORMAT, "version": VERSION, "meta": dict(meta or {}),
            "order": list(spec.order), "layers": layers, "links": links}


def save(net: Ann, path: str | Path, meta: dict[str, Any] | None = None) -> Path:
    """Write `net` to `path` atomically."""
    path = Path(path)
    for name, link in net.links.items():
        if not np.all(np.isfinite(link.W)):
            raise InputError("refusing to save non-finite weights", file=str(path),
                                path=f"links.{name}.weights")
    text = yaml.safe_dump(to_document(net, meta), sort_keys=False, default_flow_style=None,
                          width=100)
    return atomic.write_text(path, text)


# Parsed network files by (path, inode, size, mtime): the evaluation's --ros path builds the
# same three layer networks for every episode, and parsing the YAML is most of a load (5 ms
# of 6).  What is kept is immutable (the frozen spec, its weights as tuples) plus the meta,
# copied out on every hit; a changed file has another key.
_PARSED: dict[tuple, tuple] = {}
_PARSED_MAX = 32


def load(path: str | Path) -> Ann:
    """Read a network file written by `save`; any problem is one InputError."""
    try:
        st = Path(path).stat()
        key = (str(Path(path).resolve()), st.st_ino, st.st_size, st.st_mtime_ns)
    except OSError:
        key = None                               # read_yaml gives the error
    if key in _PARSED:
        spec, meta, seed = _PARSED[key]
        net = Ann(spec, seed=seed)
        net.meta = copy.deepcopy(meta)
        return net
    net = _parse(path)
    if key is not None:
        if len(_PARSED) >= _PARSED_MAX:
            _PARSED.pop(next(iter(_PARSED)))
        _PARSED[key] = (net.spec, copy.deepcopy(net.meta), net.seed)
    return net


def _parse(path: str | Path) -> Ann:
    src = read_yaml(path)
    data = src.data
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise src.error("format", f"not an ann_core network file (expected format: {FORMAT})")
    if data.get("version") != VERSION:
        raise src.error("version", f"network file version {data.get('version')!r} is not "
                                   f"supported (this ann_core reads version {VERSION})")
    for key in ("layers", "links", "meta"):
        if data.get(key) is not None and not isinstance(data[key], dict):
            raise src.error(key, f"expected a mapping of names, got {type(data[key]).__name__}")
    for name, body in (data.get("links") or {}).items():
        w = body.get("weights") if isinstance(body, dict) else None
        if not (isinstance(w, list) and w and all(isinstance(r, list) for r in w)):
            raise src.error(f"links.{name}.weights", "expected the trained weight matrix")
    spec = parse_script(src, network_file=True)
    for name, layer in spec.layers.items():
        if layer.size is None:
            raise src.error(f"layers.{name}.size", "missing 'size'")
    meta = data.get("meta") or {}
    # provenance, and the generator's seed of the rebuilt network (numpy takes none below 0)
    seed = F.positive_int(src, "meta.seed", meta["seed"], minimum=0) if "seed" in meta else 0
    net = Ann(spec, seed=seed)
    net.meta = dict(meta)
    return net
