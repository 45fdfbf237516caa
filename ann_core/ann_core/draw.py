"""A picture of a network, in the manner of the report's figures 2 and 4.

Layers stand in columns in execution order, left to right; nodes are circles, bias nodes
squares at the top of their layer.  Arcs are lines, blue for positive and red for negative
weights, their width growing with |w| (a legend says how); in a small network each
feed-forward arc's weight is written along its own line, near the next layer, just off it.
Recurrent arcs are dashed curves.  Input and output nodes carry the names the case gave
them (the network file's meta `input_names`, `output_names`), and with `activations` the
nodes are filled by their current activation.
"""
from __future__ import annotations

import io
import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")  # headless: we only ever write files
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch  # noqa: E402

from ann_core.network import Ann  # noqa: E402
from safeio import atomic  # noqa: E402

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


def _names(net: Ann, key: str, size: int) -> list[str] | None:
    names = net.meta.get(key)
    if isinstance(names, list) and len(names) == size and all(isinstance(n, str) for n in names):
        return names
    return None


# Long on purpose: one picture drawn back to front (layers, arcs by weight, nodes, labels,
# legend), each step a few lines that share the node positions.
def draw(net: Ann, path: str | Path, title: str | None = None, activations: bool = False) -> Path:
    from matplotlib.lines import Line2D

    path = Path(path)
    pos = _positions(net)
    names = {net.spec.input_layer: _names(net, "input_names", net.input.size),
             net.spec.output_layer: _names(net, "output_names", net.output.size)}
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
                    # along its own arc, near the post node, just above the line (not on it)
                    dx, dy = x1 - x0, y1 - y0
                    length = math.hypot(dx, dy)
                    t = 0.72 - 0.12 * (i % 2)             # staggered: arcs meeting at one node
                    ax.text(x0 + t * dx - 0.13 * dy / length, y0 + t * dy + 0.13 * dx / length, f"{w:+.2f}",
                            fontsize=6.5, color=color, ha="center", va="center", zorder=3,
                            rotation=math.degrees(math.atan2(dy, dx)), rotation_mode="anchor")
    amax = max((float(abs(layer.y).max()) for layer in net.layers.values() if layer.size), default=1.0) or 1.0
    cmap = plt.get_cmap("PuOr_r")
    for col, name in enumerate(net.spec.order):
        layer = net.layers[name]
        for i in range(layer.size):
            x, y = pos[(name, i)]
            a = float(layer.y[i])
            fill = cmap(0.5 + 0.5 * a / amax) if activations else "#f4f4f4"
            ax.add_patch(plt.Circle((x, y), 0.28, fc=fill, ec="black", zorder=2))
            ink = "white" if activations and abs(a) / amax > 0.6 else "black"
            ax.text(x, y, f"{a:.2f}" if activations else str(i), ha="center", va="center", fontsize=7,
                    color=ink, zorder=4)
            if names.get(name):
                side = -1 if name == net.spec.input_layer else 1
                ax.text(x + side * 0.4, y, names[name][i], ha="right" if side < 0 else "left", va="center",
                        fontsize=8, zorder=4)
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
    lowest = min(y for _, y in pos.values()) - 1.9          # room for the layer names under the columns
    ax.set_ylim(bottom=min(ax.get_ylim()[0], lowest))
    ax.set_title(title or "network", fontsize=10)
    handles = [Line2D([], [], color=POS, lw=0.4 + 3.0, label=f"positive weight, +{wmax:.2f}"),
               Line2D([], [], color=POS, lw=0.4 + 1.5, label=f"+{wmax / 2:.2f}"),
               Line2D([], [], color=NEG, lw=0.4 + 3.0, label=f"negative weight, -{wmax:.2f}"),
               Line2D([], [], color=NEG, lw=0.4 + 1.5, label=f"-{wmax / 2:.2f}"),
               Line2D([], [], color="black", marker="s", mfc="#ffe8a8", ls="", label="bias node (always 1)")]
    if activations:
        handles += [Line2D([], [], color="black", marker="o", ls="", mfc=cmap(1.0), label=f"activation +{amax:.2f}"),
                    Line2D([], [], color="black", marker="o", ls="", mfc=cmap(0.0), label=f"activation -{amax:.2f}")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=3, fontsize=7, frameon=False)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def error_curve(results, case, path: str | Path) -> Path:
    """The total squared error per epoch of each training task, on a log scale, with the
    task's threshold: the curve `train --plot` draws."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for r in results:
        if not r.history:
            continue
        epochs, errors = zip(*r.history)
        line, = ax.plot(epochs, errors, lw=1.5, label=f"task {r.task.index + 1} ({r.task.mode})")
        ax.axhline(r.task.error_threshold, color=line.get_color(), ls="--", lw=1,
                   label=f"threshold {r.task.error_threshold:g}")
        ax.annotate(f"{'reached' if r.passed else 'stopped'} at epoch {r.epochs}", (epochs[-1], errors[-1]),
                    textcoords="offset points", xytext=(-6, 8), ha="right", fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("epoch")
    ax.set_ylabel("total squared error")
    ax.set_title(f"training {Path(case.file).name} (script {case.script_name})", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return atomic.write_bytes(path, buf.getvalue())


def clip_outlying_means(ax, index, means, others) -> None:
    """One generation whose candidates mostly failed (a mean of -3 among means of 1.5)
    would squash every other line into a band: a mean far below the others (more than six
    median absolute deviations under their median, and under every value of `others`, the
    other lines) is left off the axis, an arrow at its lower edge with the value."""
    means = np.asarray(means, dtype=float)
    med = float(np.median(means))
    mad = float(np.median(np.abs(means - med))) or 1e-9
    outlying = (means < med - 6 * mad) & (means < min(others))
    if not outlying.any():
        return
    shown = list(others) + means[~outlying].tolist()
    low, top = min(shown), max(shown)
    floor = low - 0.12 * (top - low)
    ax.set_ylim(bottom=floor, top=top + 0.05 * (top - low))
    for i, mean, out in zip(index, means, outlying):
        if out:
            ax.annotate(f"mean {mean:.3g}", (i, floor), xytext=(0, 16), textcoords="offset points",
                        ha="center", fontsize=7, color="tab:gray",
                        arrowprops=dict(arrowstyle="->", color="tab:gray", lw=1))


def fitness_curve(state, task, case, path: str | Path) -> Path:
    """An evolution's learning curve: each generation's best and mean fitness and the best
    so far, against generations (and the environment steps they took)."""
    gens = state.generations
    evo = task.evolution
    pg = evo.method == "reinforce"
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    if gens:
        g = [x.index for x in gens]
        ax.plot(g, [x.mean for x in gens], lw=1.2, color="tab:gray", marker=".",
                label="the noisy policy's rollouts, mean" if pg else "generation mean")
        ax.plot(g, [x.best for x in gens], lw=1.0, color="tab:blue", marker=".",
                label="the updated weights, no noise" if pg else "generation best")
        start = [] if state.start is None else [(0, state.start)]
        validated = gens[0].validation is not None      # then the network kept is chosen on validation
        ax.step([0] * len(start) + g, [s for _, s in start] + [x.best_so_far for x in gens], where="post",
                lw=2.2, color="tab:green", alpha=0.8,
                label="best so far, training episodes" if validated else "best so far (the saved network)")
    if state.start is not None:
        ax.axhline(state.start, color="tab:red", ls="--", lw=1, label="the starting network (generation 0)")
    if gens and gens[0].validation is not None:
        g = [x.index for x in gens]
        ax.plot(g, [x.validation for x in gens], color="tab:purple", lw=1, ls=":", marker="x", ms=4,
                label="the updated weights, validation episodes" if pg else "generation best, validation episodes")
        ax.step([0] + g, [state.start_validation] + [x.validation_kept for x in gens], where="post",
                color="tab:purple", lw=1.8, label="the network kept, validation episodes")
    if gens:
        others = [x.best for x in gens] + [x.best_so_far for x in gens]
        others += [v for x in gens for v in (x.validation, x.validation_kept) if v is not None]
        others += [v for v in (state.start, state.start_validation) if v is not None]
        clip_outlying_means(ax, [x.index for x in gens], [x.mean for x in gens], others)
    from matplotlib.ticker import MaxNLocator
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    if pg:
        ax.set_xlabel(f"update ({evo.episodes} episodes x {evo.population} rollouts; "
                      f"{state.env_steps:,} environment steps in all)")
    else:
        ax.set_xlabel(f"generation ({evo.population} candidates x {evo.episodes} episodes; "
                      f"{state.env_steps:,} environment steps in all)")
    ax.set_ylabel(f"fitness ({evo.fitness})")
    how = f"REINFORCE seed {evo.seed}" if pg else f"CMA-ES seed {evo.seed}"
    ax.set_title(f"{'training' if pg else 'evolving'} {Path(case.file).name} (script {case.script_name}), {how}",
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))     # beside: no line hidden
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return atomic.write_bytes(path, buf.getvalue())
