"""A picture of a network, in the manner of the report's figures 2 and 4.

Layers stand in columns in execution order, left to right; nodes are circles, bias nodes
squares at the top of their layer.  Arcs are lines, blue for positive and red for negative
weights, their width growing with |w|; feed-forward arcs are labelled with their weight
when the network is small.  Recurrent arcs are drawn as dashed curves.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: we only ever write files
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch  # noqa: E402

from .network import Ann  # noqa: E402

POS, NEG = "#1f5fbf", "#c0392b"


def _positions(net: Ann) -> dict[tuple[str, int], tuple[float, float]]:
    """(layer, node index) -> (x, y); the bias node has index layer.size."""
    pos = {}
    for col, name in enumerate(net.spec.order):
        layer = net.layers[name]
        bias = int(layer.spec.bias_node)
        n = layer.size + bias
        for k in range(n):                      # k = 0 is the top of the column
            idx = layer.size if (bias and k == 0) else k - bias
            pos[(name, idx)] = (col * 3.0, (n - 1) / 2 - k)
    return pos


def draw(net: Ann, path: str | Path, title: str | None = None) -> Path:
    path = Path(path)
    pos = _positions(net)
    n_arcs = sum(int(link.arcs.sum()) for link in net.links.values())
    label = n_arcs <= 40
    wmax = max((abs(link.W).max() for link in net.links.values() if link.W.size), default=1.0) or 1.0
    tallest = max(layer.size + int(layer.spec.bias_node) for layer in net.layers.values())
    fig, ax = plt.subplots(figsize=(2.6 * len(net.spec.order) + 1, 0.9 * tallest + 1.6))
    for link in net.links.values():
        pre, post = link.pre, link.post
        arcs = link.arcs
        for j in range(post.size):
            for i in range(arcs.shape[1]):
                if not arcs[j, i]:
                    continue
                w = link.W[j, i]
                (x0, y0), (x1, y1) = pos[(pre.spec.name, i)], pos[(post.spec.name, j)]
                color = POS if w >= 0 else NEG
                lw = 0.4 + 3.0 * abs(w) / wmax
                if link.recurrent:
                    ax.add_patch(FancyArrowPatch((x0, y0), (x1, y1), connectionstyle="arc3,rad=0.5",
                                                 arrowstyle="->", mutation_scale=8, lw=lw,
                                                 color=color, ls="--", alpha=0.7))
                    continue
                ax.plot([x0, x1], [y0, y1], color=color, lw=lw, alpha=0.75, zorder=1)
                if label:
                    # spread labels along the arc by pre index so crossing arcs don't collide
                    t = 0.22 + 0.56 * i / max(1, arcs.shape[1] - 1)
                    ax.text(x0 + t * (x1 - x0), y0 + t * (y1 - y0), f"{w:.2f}", fontsize=7,
                            ha="center", va="center", zorder=3,
                            bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.85))
    for col, name in enumerate(net.spec.order):
        layer = net.layers[name]
        for i in range(layer.size):
            x, y = pos[(name, i)]
            ax.add_patch(plt.Circle((x, y), 0.28, fc="#f4f4f4", ec="black", zorder=2))
            ax.text(x, y, str(i), ha="center", va="center", fontsize=8, zorder=4)
        if layer.spec.bias_node:
            x, y = pos[(name, layer.size)]
            ax.add_patch(plt.Rectangle((x - 0.25, y - 0.25), 0.5, 0.5, fc="#ffe8a8", ec="black", zorder=2))
            ax.text(x, y, "1", ha="center", va="center", fontsize=8, zorder=4)
        ys = [pos[(name, i)][1] for i in range(layer.size + int(layer.spec.bias_node))]
        ax.text(col * 3.0, min(ys) - 0.8, f"{name}\n{layer.spec.activation_function}",
                ha="center", va="top", fontsize=9)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.autoscale_view()
    ax.margins(0.08)
    ax.set_title(title or "network", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
