"""The network: layers of nodes as activation vectors, links as weight matrices.

The report's design had one Python object per node and per arc; here a layer is a vector
and a link a matrix, so running and training cost a handful of numpy calls per layer.

Running one input x:
    for each layer in `order`:
        input layer:  u = x,                 y = f(u)
        other layers: u = sum over incoming links of W @ out(pre),  y = f(u)
where out(pre) is pre's activation vector with the constant 1 of its bias node appended.
A layer with a recurrent incoming link (from itself or from a layer at or after it in the
order) *settles*: it is recomputed from the current activations until no activation
moves by more than its quiescence threshold, or its max settling rounds are used up.
Recurrent links read the pre layer's activations as they stand, so a link from a later
layer carries that layer's value from the previous input (state is kept between inputs
until `reset()`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ann_core import activations
from ann_core.learning_rules import UNSUPERVISED
from ann_core.script import LayerSpec, LinkSpec, ScriptSpec
from ann_core.topology import arc_mask, initial_weights


@dataclass(eq=False)  # identity semantics: layers key dicts on the hot path
class Layer:
    spec: LayerSpec
    size: int
    act: activations.Activation
    # out = [y..., 1.0 if bias]: the vector links read, so no per-call concatenation.
    out: np.ndarray
    u: np.ndarray                               # membrane potentials (size,)
    incoming: list["Link"] = field(default_factory=list)
    recurrent: bool = False
    settling_rounds: int = 0                    # rounds used by the last settle

    def __post_init__(self) -> None:
        self._f, self._df = activations.compile_pair(self.act, self.spec.gain, self.spec.threshold)
        self.y = self.out[: self.size]          # a view: writing y writes out

    def fire(self, u: np.ndarray) -> None:
        self.u = u
        self.y[:] = self._f(u)


@dataclass(eq=False)  # identity semantics: layers key dicts on the hot path
class Link:
    spec: LinkSpec
    pre: Layer
    post: Layer
    W: np.ndarray                               # (post.size, pre.size + bias)
    mask: np.ndarray | None                     # same shape, None when every arc exists
    recurrent: bool

    @property
    def arcs(self) -> np.ndarray:
        return np.ones(self.W.shape, dtype=bool) if self.mask is None else self.mask

    @property
    def trains_by_backprop(self) -> bool:
        return self.spec.plastic and self.spec.learning_rule == "backprop"

    def add(self, dW: np.ndarray) -> None:
        self.W += dW if self.mask is None else dW * self.mask


class Ann:
    """A generated network.  Build it with `generate` (from a script) or `serialize.load`."""

    def __init__(self, spec: ScriptSpec, seed: int = 0) -> None:
        self.spec = spec
        self.seed = seed
        self.meta: dict = {}               # provenance, saved with the network
        rng = np.random.default_rng(seed)
        position = {name: i for i, name in enumerate(spec.order)}
        self.layers: dict[str, Layer] = {}
        for name in spec.order:
            ls = spec.layers[name]
            if ls.size is None:
                raise ValueError(f"layer {name!r} has no size")
            self.layers[name] = Layer(spec=ls, size=ls.size, act=activations.resolve(ls.activation_function),
                                      out=np.zeros(ls.size + int(ls.bias_node)), u=np.zeros(ls.size))
        self.links: dict[str, Link] = {}
        for name, ks in spec.links.items():
            pre, post = self.layers[ks.pre], self.layers[ks.post]
            mask = arc_mask(ks, pre.size, pre.spec.bias_node, post.size)
            W = initial_weights(ks, mask, pre.size, rng)
            link = Link(spec=ks, pre=pre, post=post, W=W, mask=None if mask.all() else mask,
                        recurrent=position[ks.pre] >= position[ks.post])
            self.links[name] = link
            post.incoming.append(link)
            post.recurrent |= link.recurrent
        self.input = self.layers[spec.input_layer]
        self.output = self.layers[spec.output_layer]
        self._run_order = [self.layers[name] for name in spec.order[1:]]
        # Backprop runs over feed-forward links only, from the output back.
        self._backward = [layer for layer in reversed(self._run_order)]
        # Inference on a network without recurrence is one matrix product and one
        # activation per layer: (W, pre.out, layer) in order, nothing else looked up.
        feedforward = not any(layer.recurrent for layer in self._run_order) and all(
            len(layer.incoming) == 1 for layer in self._run_order)
        self._plan = [(layer.incoming[0].W, layer.incoming[0].pre.out, layer)
                      for layer in self._run_order] if feedforward else None
        # Backprop on a plain chain (each layer fed by the one before it, every arc there,
        # every link trained by backprop, every layer active) needs no bookkeeping either:
        # (link, pre layer, pre is the input) from the output back.
        chain = feedforward and all(
            layer.incoming[0].pre is prev and layer.incoming[0].mask is None
            and layer.incoming[0].trains_by_backprop and layer.spec.active_during_training
            for prev, layer in zip([self.input] + self._run_order, self._run_order))
        self._chain = [(layer.incoming[0], layer.incoming[0].pre, layer.incoming[0].pre is self.input)
                       for layer in reversed(self._run_order)] if chain else None
        self._compiled = None                      # train_epoch's CompiledEpoch (False: none), made on first use
        self.reset()

    # ---- running -------------------------------------------------------------------
    def reset(self) -> None:
        """Zero every activation (the bias nodes stay at 1)."""
        for layer in self.layers.values():
            layer.out[:] = 0.0
            if layer.spec.bias_node:
                layer.out[-1] = 1.0
            layer.u = np.zeros(layer.size)

    def run(self, x: np.ndarray, training: bool = False) -> np.ndarray:
        """Run one input vector (input layer size,) and return the output activations."""
        self.input.fire(np.asarray(x, dtype=float))
        if self._plan is not None and not training:
            for W, pre_out, layer in self._plan:
                layer.u = u = W @ pre_out          # W is the link's own array: training updates it in place
                layer.y[:] = layer._f(u)
            return self.output.y.copy()
        for layer in self._run_order:
            if training and not layer.spec.active_during_training:
                layer.y[:] = 0.0
                layer.u = np.zeros(layer.size)
            elif layer.recurrent:
                self._settle(layer)
            else:
                layer.fire(self._potential(layer))
        return self.output.y.copy()

    @staticmethod
    def _potential(layer: Layer) -> np.ndarray:
        links = layer.incoming
        u = links[0].W @ links[0].pre.out          # a new array: adding in place is safe
        for link in links[1:]:
            u += link.W @ link.pre.out
        return u

    def _settle(self, layer: Layer) -> None:
        s = layer.spec
        for rounds in range(1, s.max_settling_rounds + 1):
            before = layer.y.copy()
            layer.fire(self._potential(layer))
            if np.max(np.abs(layer.y - before)) < s.quiescence_threshold:
                break
        layer.settling_rounds = rounds

    # ---- backpropagation -----------------------------------------------------------
    def _backpropagate(self, x: np.ndarray, target: np.ndarray,
                       on_link: Callable[[Link, np.ndarray], None]) -> np.ndarray:
        """Run x, pass the deltas of E = 1/2 * sum_k (target_k - y_k)^2 back, and call
        on_link(link, delta of its post layer) for every feed-forward link, just after that
        delta has gone back through the link's (still old) weights.  Returns y - target.

        Deltas: delta_out = (y - t) * f'(u_out); a layer's delta sums W^T delta over its
        outgoing feed-forward links (bias column dropped) times its own f'(u).  Recurrent
        links are treated as constant inputs (no backprop through time).
        """
        e = self.run(x, training=True) - target          # (n_out,)
        d = self.output._df(self.output.u, self.output.y)
        delta = {self.output: e if d is None else e * d}
        for layer in self._backward:
            dl = delta.pop(layer, None)
            if dl is None:
                continue
            for link in layer.incoming:
                if link.recurrent:
                    continue
                pre = link.pre
                if pre is not self.input:
                    back = link.W[:, : pre.size].T @ dl
                    dp = pre._df(pre.u, pre.y)
                    if dp is not None:
                        back *= dp
                    delta[pre] = back if pre not in delta else delta[pre] + back
                on_link(link, dl)
        return e

    def gradients(self, x: np.ndarray, target: np.ndarray) -> dict[str, np.ndarray]:
        """dE/dW for every feed-forward link, for this one input (see _backpropagate)."""
        grads: dict[str, np.ndarray] = {}

        def keep(link: Link, dl: np.ndarray) -> None:
            g = np.outer(dl, link.pre.out)
            grads[link.spec.name] = g if link.mask is None else g * link.mask
        self._backpropagate(x, np.asarray(target, dtype=float), keep)
        return grads

    def backprop_step(self, x: np.ndarray, target: np.ndarray) -> float:
        """One per-sample gradient step on every plastic backprop link; returns that
        sample's squared error sum_k (t_k - y_k)^2, measured before the step."""
        if self._chain is not None:
            return self._chain_step(x, target)
        e = self._backpropagate(x, target, self._descend)
        return float(e @ e)

    def _chain_step(self, x: np.ndarray, target: np.ndarray) -> float:
        """backprop_step on a plain chain: the same arithmetic in the same order as
        _backpropagate + _descend (so the same weights to the bit), without its lookups."""
        e = self.run(x) - target                               # (n_out,); every layer active
        out = self.output
        d = out._df(out.u, out.y)
        delta = e if d is None else e * d
        for link, pre, is_input in self._chain:
            if not is_input:
                back = link.W[:, : pre.size].T @ delta         # through the old weights
                dp = pre._df(pre.u, pre.y)
                if dp is not None:
                    back *= dp
            link.W -= (link.spec.learning_rate * delta)[:, None] * pre.out
            if not is_input:
                delta = back
        return float(e @ e)

    def _compile_chain(self):
        """The compiled epoch of this chain (chain_epoch.py), or False when a layer's
        activation has none (then train_epoch stays on numpy)."""
        from ann_core.chain_epoch import CompiledEpoch    # heavy: numba, imported only to train
        links = [link for link, _, _ in reversed(self._chain)]
        return CompiledEpoch.of([self.input] + self._run_order, links) or False

    @staticmethod
    def _descend(link: Link, dl: np.ndarray) -> None:
        if link.trains_by_backprop:
            step = (link.spec.learning_rate * dl)[:, None] * link.pre.out
            link.W -= step if link.mask is None else step * link.mask

    def train_epoch(self, inputs: np.ndarray, targets: np.ndarray) -> float:
        """One per-sample backprop pass over the rows; the total squared error seen."""
        if self._chain is not None:
            if self._compiled is None:
                self._compiled = self._compile_chain()
            if self._compiled:
                return self._compiled(inputs, targets)
        err = 0.0
        for x, t in zip(inputs, targets):
            err += self.backprop_step(x, t)
        return err

    # ---- unsupervised learning -------------------------------------------------------
    def hebbian_step(self, x: np.ndarray) -> None:
        """Run x, then apply each plastic link's Hebbian or Oja rule."""
        self.run(x, training=True)
        for link in self.links.values():
            rule = UNSUPERVISED.get(link.spec.learning_rule)
            if rule is not None and link.spec.plastic:
                link.add(rule(link.W, link.pre.out, link.post.y, link.spec.learning_rate))

    # ---- inspection --------------------------------------------------------------------
    def weights(self) -> dict[str, np.ndarray]:
        return {name: link.W.copy() for name, link in self.links.items()}


def generate(spec: ScriptSpec, seed: int = 0) -> Ann:
    """The report's Generator: a fresh network from a (size-complete) script."""
    return Ann(spec, seed=seed)
