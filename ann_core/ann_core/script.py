"""Script files: the topology and settings of a network (the report's appendix B).

A script has three sections:

    layers:  name -> {size, activation_function, gain, threshold, bias_node,
                      quiescence_threshold, max_settling_rounds, active_during_training}
    links:   name -> {pre, post, connection_type, connection_probability, connection_seed,
                      arcs, learning_rate, learning_rule, plastic, weights, display}
    order:   [layer names]  - the execution order; the first is the input layer, the last
                              the output layer

Anything left out comes from `defaults.yml`.  A link whose `post` stands at or before its
`pre` in the order (including a layer linked to itself) is *recurrent*: its post layer
settles (see network.py).

Connection types, for a link from a pre layer of m nodes to a post layer of n nodes
(arc (i, j) goes from pre node i to post node j; indices, never node objects, are compared):
    full         every i to every j
    one-to-one   i to j exactly when i == j (needs m == n)
    triangular   i to j exactly when i <= j: pre node 0 reaches every post node, pre node
                 m-1 only post nodes m-1 and up (an upper-triangular pattern, as for
                 ordered lateral connections)
    stochastic   each arc exists with `connection_probability`, drawn from
                 `connection_seed` (the same seed gives the same arcs)
    custom       exactly the arcs listed in `arcs` as [pre, post, weight]
The pre layer's bias node, if it has one, connects to every post node in all types but
`custom`, where it is written as pre index 'bias'.

Initial weights: a number (every arc starts there), a random range [low, high] (uniform,
from the network's seed) or an explicit matrix of n rows and m (+1 with bias) columns, the
bias weight last.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from ann_core import activations
from ann_core.defaults import defaults
from safeio import fields as F
from safeio.errors import did_you_mean
from safeio.yamlfile import Source

CONNECTION_TYPES = ("full", "one-to-one", "triangular", "stochastic", "custom")

# Bounds checked at load time, so that no script or network file can exhaust memory or
# time, or overflow: each is refused with one line naming the field.
MAX_LAYERS = 100
MAX_LINKS = 1000
MAX_LAYER_SIZE = 10_000            # nodes in one layer
MAX_LINK_WEIGHTS = 1_000_000       # arcs of one link (post x pre, bias included)
MAX_SETTLING_ROUNDS = 10_000
MAX_WEIGHT = 1e6                   # |weight|, initial or trained
MAX_PARAMETER = 1e6                # |gain|, |threshold|, learning_rate, quiescence_threshold
MAX_RUN_COST = 100_000_000         # multiply-adds to run one input, settling rounds included
LEARNING_RULES = ("backprop", "hebbian", "oja", "none")


@dataclass(frozen=True)
class LayerSpec:
    name: str
    size: int | None
    activation_function: str
    gain: float
    threshold: float
    bias_node: bool
    quiescence_threshold: float
    max_settling_rounds: int
    active_during_training: bool


@dataclass(frozen=True)
class LinkSpec:
    name: str
    pre: str
    post: str
    connection_type: str
    connection_probability: float
    connection_seed: int
    # custom arcs: (pre index, -1 for the bias node; post index; weight)
    arcs: tuple[tuple[int, int, float], ...] | None
    learning_rate: float
    learning_rule: str
    plastic: bool
    # float: fixed; (low, high): random range; tuple of rows: explicit matrix
    weights: Any
    display: bool
    # Only in network files: the saved arc pattern (rows of 0/1), None for "full".
    mask: tuple[tuple[int, ...], ...] | None = None


@dataclass(frozen=True)
class ScriptSpec:
    file: str
    layers: dict[str, LayerSpec]
    links: dict[str, LinkSpec]
    order: tuple[str, ...]
    # line of every field, for errors found after parsing (e.g. once the input size is known)
    lines: dict[str, int] = field(default_factory=dict, compare=False, repr=False)

    @property
    def input_layer(self) -> str:
        return self.order[0]

    @property
    def output_layer(self) -> str:
        return self.order[-1]


# Long on purpose: the script's sections checked in the file's own order (layers, links,
# order), each refusal naming its field; the pieces share the layer table being built.
def parse_script(src: Source, *, network_file: bool = False) -> ScriptSpec:
    """Validate a parsed script (or the topology part of a network file)."""
    data = src.data
    if data is None:
        raise src.error("", "the file is empty")
    top = F.mapping(src, "", data)
    allowed = ["layers", "links", "order"]
    if network_file:
        allowed += ["format", "version", "meta"]
    F.check_keys(src, "", top, allowed)
    for key in ("layers", "order"):
        if key not in top:
            raise src.error(key, f"missing '{key}' section")

    layers_raw = F.mapping(src, "layers", top["layers"])
    if not layers_raw:
        raise src.error("layers", "no layers")
    if len(layers_raw) > MAX_LAYERS:
        raise src.error("layers", f"at most {MAX_LAYERS} layers, got {len(layers_raw)}")
    layers = {str(name): _layer(src, f"layers.{name}", str(name), body)
              for name, body in layers_raw.items()}

    order_raw = top["order"]
    if not isinstance(order_raw, list) or not order_raw:
        raise src.error("order", "expected a non-empty list of layer names")
    order: list[str] = []
    for i, name in enumerate(order_raw):
        path = f"order.{i}"
        name = F.text(src, path, name)
        if name not in layers:
            raise src.error(path, f"unknown layer '{name}'{did_you_mean(name, layers)}")
        if name in order:
            raise src.error(path, f"layer '{name}' appears twice in the order")
        order.append(name)
    for name in layers:
        if name not in order:
            raise src.error(f"layers.{name}", f"layer '{name}' is missing from 'order'")
    for name in order[1:]:
        if layers[name].size is None:
            raise src.error(f"layers.{name}.size", "missing 'size' (only the input layer "
                                                   "may take its size from the case)")

    links_raw = F.mapping(src, "links", top.get("links") or {}) if "links" in top else {}
    if len(links_raw) > MAX_LINKS:
        raise src.error("links", f"at most {MAX_LINKS} links, got {len(links_raw)}")
    links = {str(name): _link(src, f"links.{name}", str(name), body, layers, network_file)
             for name, body in links_raw.items()}

    fed = {link.post for link in links.values()}
    if order[0] in fed:
        name = next(n for n, link in links.items() if link.post == order[0])
        raise src.error(f"links.{name}.post",
                        f"the input layer '{order[0]}' (first in the order) cannot receive links")
    for name in order[1:]:
        if name not in fed:
            raise src.error(f"layers.{name}", f"layer '{name}' gets no input: no link has "
                                              f"post: {name}")
    spec = ScriptSpec(file=src.file, layers=layers, links=links, order=tuple(order),
                      lines=src.lines)
    for name, link in links.items():
        _check_shapes(src, f"links.{name}", link, spec)
    check_run_cost(src, spec)
    return spec


def run_cost(spec: ScriptSpec) -> int | None:
    """Multiply-adds to run one input (None while the input size is unknown): every
    incoming arc of a layer, times its max settling rounds when it settles."""
    position = {name: i for i, name in enumerate(spec.order)}
    total = 0
    for name in spec.order[1:]:
        incoming = [k for k in spec.links.values() if k.post == name]
        arcs = 0
        for k in incoming:
            pre = spec.layers[k.pre]
            if pre.size is None:
                return None
            arcs += spec.layers[name].size * (pre.size + int(pre.bias_node))
        settles = any(position[k.pre] >= position[name] for k in incoming)
        total += arcs * (spec.layers[name].max_settling_rounds if settles else 1)
    return total


def check_run_cost(src: Source, spec: ScriptSpec) -> None:
    cost = run_cost(spec)
    if cost is not None and cost > MAX_RUN_COST:
        raise src.error("layers", f"running one input would take {cost:,} multiply-adds (arcs x settling "
                                  f"rounds), more than {MAX_RUN_COST:,}")


def _layer(src: Source, path: str, name: str, body: Any) -> LayerSpec:
    d = defaults()["layer"]
    body = {} if body is None else F.mapping(src, path, body)
    F.check_keys(src, path, body, d)
    v = {**d, **body}
    size = None if v["size"] is None else F.positive_int(src, f"{path}.size", v["size"], maximum=MAX_LAYER_SIZE)
    act = F.choice(src, f"{path}.activation_function", v["activation_function"],
                   activations.NAMES, "activation function")
    return LayerSpec(
        name=name, size=size,
        activation_function=activations.canonical(act),
        gain=F.number(src, f"{path}.gain", v["gain"], MAX_PARAMETER),
        threshold=F.number(src, f"{path}.threshold", v["threshold"], MAX_PARAMETER),
        bias_node=F.boolean(src, f"{path}.bias_node", v["bias_node"]),
        quiescence_threshold=_non_negative(src, f"{path}.quiescence_threshold",
                                           v["quiescence_threshold"]),
        max_settling_rounds=F.positive_int(src, f"{path}.max_settling_rounds",
                                           v["max_settling_rounds"], maximum=MAX_SETTLING_ROUNDS),
        active_during_training=F.boolean(src, f"{path}.active_during_training",
                                         v["active_during_training"]),
    )


def _non_negative(src: Source, path: str, value: Any) -> float:
    x = F.number(src, path, value, MAX_PARAMETER)
    if x < 0:
        raise src.error(path, f"must not be negative, got {value}")
    return x


def _link(src: Source, path: str, name: str, body: Any, layers: dict[str, LayerSpec],
          network_file: bool) -> LinkSpec:
    d = dict(defaults()["link"])
    if network_file:
        d["mask"] = None
    body = F.mapping(src, path, body)
    F.check_keys(src, path, body, d)
    for end in ("pre", "post"):
        if end not in body:
            raise src.error(f"{path}.{end}", f"missing '{end}' (the link's "
                                             f"{'source' if end == 'pre' else 'destination'} layer)")
        layer = F.text(src, f"{path}.{end}", body[end])
        if layer not in layers:
            raise src.error(f"{path}.{end}", f"unknown layer '{layer}'{did_you_mean(layer, layers)}")
    v = {**d, **body}
    ctype = F.choice(src, f"{path}.connection_type", v["connection_type"],
                     CONNECTION_TYPES, "connection type")
    prob = F.number(src, f"{path}.connection_probability", v["connection_probability"])
    if not 0.0 <= prob <= 1.0:
        raise src.error(f"{path}.connection_probability", f"must be between 0 and 1, got {prob}")
    seed = F.positive_int(src, f"{path}.connection_seed", v["connection_seed"], minimum=0)
    arcs = None
    if ctype == "custom":
        if v["arcs"] is None:
            raise src.error(f"{path}.arcs", "connection_type custom needs 'arcs': "
                                            "a list of [pre, post, weight]")
        arcs = _arcs(src, f"{path}.arcs", v["arcs"])
    elif v["arcs"] is not None:
        raise src.error(f"{path}.arcs", "'arcs' is only for connection_type: custom")
    rate = _non_negative(src, f"{path}.learning_rate", v["learning_rate"])
    rule = F.choice(src, f"{path}.learning_rule", v["learning_rule"], LEARNING_RULES,
                    "learning rule")
    mask = None
    if network_file and v.get("mask") is not None:
        mask = tuple(tuple(int(x) for x in row) for row in
                     _matrix(src, f"{path}.mask", v["mask"], binary=True))
    return LinkSpec(
        name=name, pre=body["pre"], post=body["post"], connection_type=ctype,
        connection_probability=prob, connection_seed=seed, arcs=arcs,
        learning_rate=rate, learning_rule=rule,
        plastic=F.boolean(src, f"{path}.plastic", v["plastic"]),
        weights=_weights(src, f"{path}.weights", v["weights"]),
        display=F.boolean(src, f"{path}.display", v["display"]),
        mask=mask,
    )


def _arcs(src: Source, path: str, raw: Any) -> tuple[tuple[int, int, float], ...]:
    if not isinstance(raw, list) or not raw:
        raise src.error(path, "expected a non-empty list of [pre, post, weight]")
    if len(raw) > MAX_LINK_WEIGHTS:
        raise src.error(path, f"at most {MAX_LINK_WEIGHTS:,} arcs, got {len(raw):,}")
    out = []
    for i, arc in enumerate(raw):
        p = f"{path}.{i}"
        if not isinstance(arc, list) or len(arc) != 3:
            raise src.error(p, "expected [pre, post, weight]")
        pre = -1 if arc[0] == "bias" else F.positive_int(src, f"{p}.0", arc[0], minimum=0, maximum=MAX_LAYER_SIZE)
        post = F.positive_int(src, f"{p}.1", arc[1], minimum=0, maximum=MAX_LAYER_SIZE)
        out.append((pre, post, F.number(src, f"{p}.2", arc[2], MAX_WEIGHT)))
    return tuple(out)


def _matrix(src: Source, path: str, raw: list, binary: bool = False) -> tuple[tuple[float, ...], ...]:
    if not isinstance(raw, list) or not raw or not all(isinstance(r, list) for r in raw):
        raise src.error(path, "expected a matrix: a list of rows")
    if sum(len(r) for r in raw) > MAX_LINK_WEIGHTS:
        raise src.error(path, f"at most {MAX_LINK_WEIGHTS:,} values")
    rows = []
    for i, row in enumerate(raw):
        vals = tuple(F.number(src, f"{path}.{i}.{j}", x, MAX_WEIGHT) for j, x in enumerate(row))
        if binary and any(x not in (0.0, 1.0) for x in vals):
            raise src.error(f"{path}.{i}", "a mask holds only 0 and 1")
        rows.append(vals)
    widths = {len(r) for r in rows}
    if len(widths) != 1:
        raise src.error(path, f"rows of different widths {sorted(widths)}")
    return tuple(rows)


def _weights(src: Source, path: str, raw: Any) -> Any:
    if isinstance(raw, list) and raw and all(isinstance(r, list) for r in raw):
        return _matrix(src, path, raw)
    if isinstance(raw, list):
        if len(raw) != 2:
            raise src.error(path, "expected a number, a range [low, high] or a matrix")
        low = F.number(src, f"{path}.0", raw[0], MAX_WEIGHT)
        high = F.number(src, f"{path}.1", raw[1], MAX_WEIGHT)
        if low > high:
            raise src.error(path, f"range [{low}, {high}] has low above high")
        return (low, high)
    return F.number(src, path, raw, MAX_WEIGHT)


def _check_shapes(src: Source, path: str, link: LinkSpec, spec: ScriptSpec) -> None:
    """Shape checks that need both layer sizes (skipped while the input size is unknown)."""
    pre, post = spec.layers[link.pre], spec.layers[link.post]
    m, n = pre.size, post.size
    if m is None:
        return
    cols = m + int(pre.bias_node)
    if n * cols > MAX_LINK_WEIGHTS:
        raise src.error(path, f"{n} x {cols} = {n * cols:,} arcs, more than the {MAX_LINK_WEIGHTS:,} "
                              f"a link may have")
    if link.connection_type == "one-to-one" and m != n:
        raise src.error(f"{path}.connection_type",
                        f"one-to-one needs layers of equal size, '{link.pre}' has {m} and "
                        f"'{link.post}' has {n}")
    if link.arcs:
        for i, (a, b, _w) in enumerate(link.arcs):
            if a == -1 and not pre.bias_node:
                raise src.error(f"{path}.arcs.{i}.0", f"layer '{link.pre}' has no bias node")
            if a >= m:
                raise src.error(f"{path}.arcs.{i}.0", f"pre index {a} outside layer "
                                                      f"'{link.pre}' of {m} nodes")
            if b >= n:
                raise src.error(f"{path}.arcs.{i}.1", f"post index {b} outside layer "
                                                      f"'{link.post}' of {n} nodes")
    for key, value in (("weights", link.weights), ("mask", link.mask)):
        if isinstance(value, tuple) and value and isinstance(value[0], tuple):
            if len(value) != n or len(value[0]) != cols:
                raise src.error(f"{path}.{key}",
                                f"matrix is {len(value)}x{len(value[0])}, expected {n}x{cols} "
                                f"({n} '{link.post}' nodes by {m} '{link.pre}' nodes"
                                f"{' + bias' if pre.bias_node else ''})")


def with_input_size(spec: ScriptSpec, src: Source, width: int, path: str) -> ScriptSpec:
    """The script with its input layer's size fixed to `width` (the case's row width).

    A script that gives the size must agree with the case; one that leaves it out takes
    it, and the shape checks that had to wait for it run now.
    """
    name = spec.input_layer
    size = spec.layers[name].size
    if size is not None:
        if size != width:
            raise src.error(path, f"row has {width} values but input layer '{name}' of "
                                  f"{spec.file} has {size} nodes")
        return spec
    layers = dict(spec.layers)
    layers[name] = replace(layers[name], size=width)
    fixed = replace(spec, layers=layers)
    script_src = Source(file=spec.file, data=None, lines=spec.lines)
    for link_name, link in fixed.links.items():
        _check_shapes(script_src, f"links.{link_name}", link, fixed)
    check_run_cost(script_src, fixed)
    return fixed
