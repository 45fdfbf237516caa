"""The picture of a run, in the world's own coordinates: metres on both axes.

Walls and blocks in their colours, the trail with a mark every 10 s of sim time, the start
(a hollow ring) and the end (the robot's body at its true size, with its heading), every
collision where it happened, and the region where the target counts as reached (the target
block grown by the robot's radius and the reach distance: where the robot's centre must
be) drawn at its true size.
"""
from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from epuck_common import epuck
from epuck_sim_node.geometry import grown, shape_corners
from epuck_sim_node.world import BLOCK, TARGET, WALL, World
from safeio import atomic

TRAIL = (0.85, 0.2, 0.6)
START = (0.1, 0.5, 0.1)
ROBOT = (0.25, 0.25, 0.3)
COLLISION = (0.85, 0.1, 0.1)
REACH = (0.0, 0.55, 0.0)
TIME_MARK_S = 10.0
TRAILS = ((0.85, 0.2, 0.6), (0.1, 0.45, 0.85), (0.9, 0.5, 0.0), (0.45, 0.2, 0.75), (0.0, 0.6, 0.55), (0.6, 0.4, 0.2))


def _groups(rows: np.ndarray, marks: list[int], near: float = 0.05) -> list[tuple[int, int]]:
    """Time marks as (first, last) runs: a robot that stands still for a while gets one
    label "30-110 s" instead of a pile of them."""
    groups: list[tuple[int, int]] = []
    for i in marks:
        if groups and math.hypot(*(rows[i, 1:3] - rows[groups[-1][0], 1:3])) < near:
            groups[-1] = (groups[-1][0], i)
        else:
            groups.append((i, i))
    return groups


# Long on purpose: one picture drawn back to front (walls, blocks, reach region, trails,
# marks, legend), each layer a few lines that share the axes and the colours.
def draw(world: World, outcome, file: Path, names: list[str] | None = None) -> Path:
    """The picture of a run: `outcome` one robot's Outcome, or a list of them (one per
    robot, named by `names`, each trail in its own colour)."""
    outcomes = list(outcome) if isinstance(outcome, (list, tuple)) else [outcome]
    names = names or [r.name for r in world.robots]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Polygon, Rectangle

    c = world.config
    hw, hh = c.arena_width / 2, c.arena_height / 2
    fig, ax = plt.subplots(figsize=(6.6, 7.2))
    ax.add_patch(Rectangle((-hw, -hh), c.arena_width, c.arena_height, fc=c.floor_color, ec="none", zorder=0))
    targets = []
    for shape, surface in world.surfaces.items():
        if surface.kind not in (WALL, BLOCK, TARGET):
            continue
        corners = shape_corners(shape)
        ax.add_patch(Polygon(corners, fc=surface.color, ec="black" if surface.kind == TARGET else "none",
                             lw=1.0, zorder=2))
        if surface.kind == TARGET:
            targets.append(corners)
    for target in targets:
        ax.add_patch(Polygon(grown(target, epuck.BODY_RADIUS + c.reach_distance), fill=False, ec=REACH,
                             ls="--", lw=1.2, zorder=3))
    several = len(outcomes) > 1
    for k, outcome in enumerate(outcomes):
        trail = TRAIL if not several else TRAILS[k % len(TRAILS)]
        rows = np.array(outcome.trajectory) if outcome.trajectory else np.zeros((0, 4))
        if len(rows):
            ax.plot(rows[:, 1], rows[:, 2], color=trail, lw=1.6, zorder=4)
            marks = [i for i in range(1, len(rows)) if rows[i, 0] // TIME_MARK_S > rows[i - 1, 0] // TIME_MARK_S]
            for first, last in _groups(rows, marks):
                ax.plot(rows[first, 1], rows[first, 2], "o", color=trail, ms=4, zorder=5)
                label = f"{rows[first, 0]:.0f} s" if first == last else f"{rows[first, 0]:.0f}-{rows[last, 0]:.0f} s"
                ax.annotate(label, (rows[first, 1], rows[first, 2]), textcoords="offset points",
                            xytext=(4, 4), fontsize=7, color=trail, zorder=6)
            x0, y0 = rows[0, 1], rows[0, 2]
            ax.add_patch(Circle((x0, y0), epuck.BODY_RADIUS, fill=False, ec=START, lw=1.5, zorder=5))
            x, y, yaw = rows[-1, 1:]
            ax.add_patch(Circle((x, y), epuck.BODY_RADIUS, fc=ROBOT if not several else trail, ec="white",
                                lw=0.8, zorder=7))
            ax.plot([x, x + epuck.BODY_RADIUS * math.cos(yaw)], [y, y + epuck.BODY_RADIUS * math.sin(yaw)],
                    color="white", lw=1.5, zorder=8)
            if several:
                ax.annotate(names[k], (x, y), textcoords="offset points", xytext=(0, -14), ha="center",
                            fontsize=8, color=trail, weight="bold", zorder=9)
        for _, cx, cy in outcome.collision_points:
            ax.plot(cx, cy, "x", color=COLLISION, ms=9, mew=2.2, zorder=9)
    margin = c.wall_thickness + 0.02
    ax.set_xlim(-hw - margin, hw + margin)
    ax.set_ylim(-hh - margin, hh + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, color="white", lw=0.6, alpha=0.7, zorder=1)
    ax.set_axisbelow(True)
    if several:
        parts = [f"{n}: " + (f"reached at {o.time_to_target_s:.1f} s" if o.reached_target else "not reached")
                 + f", {o.collisions} coll." for n, o in zip(names, outcomes)]
        ax.set_title("; ".join(parts), fontsize=9)
    else:
        outcome = outcomes[0]
        what = (f"target reached at {outcome.time_to_target_s:.2f} s" if outcome.reached_target
                else "target not reached")
        ax.set_title(f"{what}; {outcome.collisions} collision{'s' if outcome.collisions != 1 else ''}; "
                     f"{outcome.path_length_m:.2f} m in {outcome.sim_time_s:.1f} s", fontsize=10)
    handles = [Line2D([], [], color=TRAIL if not several else "0.4", lw=2, marker="o", ms=4,
                      label=f"trail{'s' if several else ''}, a dot every {TIME_MARK_S:.0f} s"),
               Line2D([], [], color=START, marker="o", ls="", mfc="none", ms=9, label="start"),
               Line2D([], [], color=ROBOT, marker="o", ls="", ms=9, label="end (robot, heading)"),
               Line2D([], [], color=COLLISION, marker="x", ls="", ms=8, mew=2, label="collision"),
               Line2D([], [], color=REACH, ls="--", label=f"reached inside (reach {c.reach_distance * 100:.0f} cm)")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=3, fontsize=8, frameon=False)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())
