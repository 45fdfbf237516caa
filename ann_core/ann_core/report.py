"""Text output: the testing table and the weights/activations dump of `show`."""
from __future__ import annotations

import numpy as np

from ann_core.network import Ann
from ann_core.training import TaskResult


def fmt_row(row: np.ndarray, digits: int = 3) -> str:
    return " ".join(f"{v:.{digits}g}" if abs(v - round(v)) > 1e-12 else f"{int(round(v))}"
                    for v in row)


def testing_table(result: TaskResult) -> str:
    t = result.task
    verdict = "PASS" if result.passed else "FAIL"
    head = (f"testing task {t.index + 1}: total squared error {result.error:.6g} "
            f"(threshold {t.error_threshold:g}) {verdict}")
    rows = [("input", "expected", "actual", "error", "")]
    for i, x in enumerate(t.inputs):
        err = float(np.sum((t.outputs[i] - result.actual[i]) ** 2))
        rows.append((fmt_row(x), fmt_row(t.outputs[i]),
                     " ".join(f"{v:+.4f}" for v in result.actual[i]), f"{err:.3g}",
                     f"# {t.labels[i]}" if t.labels[i] else ""))
    widths = [max(len(r[c]) for r in rows) for c in range(4)]
    lines = [head] + ["  " + "  ".join(r[c].ljust(widths[c]) for c in range(4)) + ("  " + r[4] if r[4] else "")
                      for r in rows]
    return "\n".join(line.rstrip() for line in lines)


def training_line(result: TaskResult) -> str:
    t = result.task
    if result.evolution is not None:
        st = result.evolution
        if t.evolution.method == "reinforce":
            return (f"training task {t.index + 1} ({t.mode}): best fitness {st.best:.6g} after {result.epochs} "
                    f"updates of {t.evolution.episodes} episode{'s' if t.evolution.episodes != 1 else ''} "
                    f"x {t.evolution.population} rollouts ({st.env_steps:,} environment steps)")
        return (f"training task {t.index + 1} ({t.mode}): best fitness {st.best:.6g} after {result.epochs} "
                f"generations of {t.evolution.population} ({t.evolution.episodes} episode"
                f"{'s' if t.evolution.episodes != 1 else ''} each, {st.env_steps:,} environment steps)")
    if np.isnan(result.error):
        return f"training task {t.index + 1} ({t.mode}): {result.epochs} epochs"
    state = (f"reached the threshold {t.error_threshold:g} after {result.epochs} epochs"
             if result.passed else result.advice())
    return (f"training task {t.index + 1} ({t.mode}): total squared error "
            f"{result.error:.6g}; {state}")


def weights_text(net: Ann) -> str:
    """Each link's weight matrix: a row per post node, a column per pre node (bias last)."""
    out = []
    for name, link in net.links.items():
        pre, post = link.pre, link.post
        cols = [f"{pre.spec.name}[{i}]" for i in range(pre.size)]
        if pre.spec.bias_node:
            cols.append("bias")
        kind = " (recurrent)" if link.recurrent else ""
        out.append(f"link {name}: {pre.spec.name} -> {post.spec.name}, "
                   f"{link.spec.connection_type}, rule {link.spec.learning_rule}{kind}")
        width = max(9, *(len(c) for c in cols))
        out.append(" " * 12 + "".join(c.rjust(width + 1) for c in cols))
        arcs = link.arcs
        for j in range(post.size):
            cells = [f"{link.W[j, i]:+.4f}" if arcs[j, i] else "." for i in range(len(cols))]
            out.append(f"{post.spec.name}[{j}]".ljust(12) + "".join(c.rjust(width + 1) for c in cells))
        out.append("")
    return "\n".join(out).rstrip()


def activations_text(net: Ann) -> str:
    lines = []
    for name in net.spec.order:
        layer = net.layers[name]
        bias = " + bias 1" if layer.spec.bias_node else ""
        lines.append(f"{name:>12} ({layer.spec.activation_function}): "
                     + " ".join(f"{v:+.4f}" for v in layer.y) + bias)
    return "\n".join(lines)
