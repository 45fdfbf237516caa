"""`make docs`: draw the README's pictures from the current code.

  docs/run.png               the trajectory picture of `make demo` (copied from out/demo/)
  docs/avoidance-network.png `python -m ann_core show ... --png`
  docs/simulator.png         the default world from above after a few steps, and the camera image
  docs/live-view.png         what the Foxglove live view of a run sends, as a client receives it
  docs/viewer.png            the live view in a real Foxglove-protocol app, in headless Chromium
  docs/evolve.png            the shipped evolved networks: their learning curves, and the
                             comparison with the report's networks on held-out worlds
  docs/reflex.png            one cluttered world driven by the report's rule, and by the full
                             controller (safety reflex, a stronger seek layer)
  docs/wall-following.png    a target behind a wall: the report's two layers, and the full
                             controller whose wander layer follows the wall to its gap
  docs/layout.png            the workspace's packages on floors, drawn from their imports
"""
from __future__ import annotations

import ast
import io
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from epuck_common import epuck  # noqa: E402
from epuck_sim_node import topdown  # noqa: E402
from epuck_sim_node.world import World  # noqa: E402
from epuck_sim_node.world_config import load_world  # noqa: E402
from safeio import atomic  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def simulator_picture(file: Path) -> Path:
    world = World(load_world(None), seed=0)
    world.set_wheel_speeds(5.0, 4.2)                     # a gentle left arc, so there is a trail
    for _ in range(12):
        world.step()
    fig, (top, cam) = plt.subplots(1, 2, figsize=(9.2, 4.2), gridspec_kw={"width_ratios": [1, 1.33]})
    top.imshow(topdown.render(world, 400))
    top.set_title("sim/topdown: arena, trail, target ring", fontsize=10)
    cam.imshow(world.camera_image(), interpolation="nearest")
    cam.set_title(f"camera/image_raw ({epuck.CAMERA_WIDTH} x {epuck.CAMERA_HEIGHT} rgb8)", fontsize=10)
    for ax in (top, cam):
        ax.axis("off")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())


def _yaw(q) -> float:
    return 2 * math.atan2(q.z, q.w)


def _launch_with_live_view(*args: str) -> tuple[subprocess.Popen, int]:
    """The launcher with --foxglove on a free port, on a private domain; its output drained."""
    from epuck_common.ros_env import private_domain

    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_DOMAIN_ID=private_domain())
    run = subprocess.Popen([sys.executable, "-m", "epuck_bringup", *args, "--foxglove", "0"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    lines: list[str] = []
    for line in run.stdout:
        lines.append(line)
        m = re.search(r"Foxglove live view: ws://127\.0\.0\.1:(\d+)", line)
        if m:
            threading.Thread(target=lambda: [lines.append(x) for x in run.stdout], daemon=True).start()
            return run, int(m.group(1))
    raise RuntimeError("the launcher did not start the live view:\n" + "".join(lines[-20:]))


def viewer_picture(file: Path) -> Path:
    """The live view in the real app (epuck_viz.viewer: Foxglove Studio's web bundle) in a
    headless Chromium, 14 s into a run."""
    from epuck_viz import viewer

    run, port = _launch_with_live_view("--rtf", "1", "--duration", "40")
    try:
        with viewer.ViewerServer(viewer.default_dir(), port=0).started() as server:
            return viewer.screenshot(server.url(f"ws://127.0.0.1:{port}"), file, wait_s=14)
    finally:
        run.send_signal(signal.SIGINT)
        run.wait()


def live_view_picture(file: Path) -> Path:
    """Run the system with --foxglove, watch it with a Foxglove-protocol client for the whole
    run, and draw what came: the /scene from above (with the robot placed by /tf), the
    camera image, the IR ranges and the commands over time."""
    import numpy as np
    from matplotlib.patches import Circle, Polygon

    from epuck_tools.bag import typestore
    from epuck_viz.foxglove_client import FoxgloveClient
    from epuck_common import tf_tree

    run, port = _launch_with_live_view("--rtf", "2", "--duration", "26")
    ir = [f"/ps{i}" for i in range(8)]
    client = FoxgloveClient(f"ws://127.0.0.1:{port}")
    client.subscribe("/scene", "/tf", "/camera/image_raw", "/cmd_vel", *ir)
    while run.poll() is None and not client.closed:
        client.pump(0.2)
    run.wait()
    client.close()
    store = typestore()

    scene = {e.id: e for e in client.decode_protobuf("/scene", client.messages["/scene"][-1]).entities}
    tf = {(t.parent_frame_id, t.child_frame_id): t for t in client.decode_protobuf("/tf", client.messages["/tf"][-1]).transforms}
    pose = (0.0, 0.0, 0.0)
    for link in (("world", "odom"), ("odom", "base_link")):
        t = tf[link]
        pose = tf_tree.compose(pose, (t.translation.x, t.translation.y, _yaw(t.rotation)))

    fig = plt.figure(figsize=(12, 6.2))
    grid = fig.add_gridspec(3, 2, width_ratios=[1.25, 1], hspace=0.55, wspace=0.15)
    top = fig.add_subplot(grid[:, 0])
    for cube in scene["arena"].cubes:
        c, yaw = cube.pose.position, _yaw(cube.pose.orientation)
        hx, hy = cube.size.x / 2, cube.size.y / 2
        corners = [(c.x + math.cos(yaw) * dx - math.sin(yaw) * dy, c.y + math.sin(yaw) * dx + math.cos(yaw) * dy)
                   for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]
        top.add_patch(Polygon(corners, color=(cube.color.r, cube.color.g, cube.color.b), alpha=cube.color.a))
    for entity, style in (("reach", dict(color="green", lw=1.2)), ("trail", dict(color=(0.85, 0.2, 0.6), lw=1.2))):
        for line in scene[entity].lines:
            pts = np.array([(p.x, p.y) for p in line.points])
            if entity == "reach":
                pts = np.vstack([pts, pts[:1]])
            top.plot(pts[:, 0], pts[:, 1], **style, label="reach region" if entity == "reach" else "trail")
    radius = scene["robot"].cylinders[0].size.x / 2
    top.add_patch(Circle(pose[:2], radius, color=(0.25, 0.25, 0.3), alpha=0.85, label="robot (base_link from /tf)"))
    top.arrow(pose[0], pose[1], 1.2 * radius * math.cos(pose[2]), 1.2 * radius * math.sin(pose[2]),
              width=0.004, color="white", length_includes_head=True)
    for ray in scene["ir"].lines:
        ends = [tf_tree.compose(pose, (p.x, p.y, 0.0))[:2] for p in ray.points]
        top.plot(*zip(*ends), color=(ray.color.r, ray.color.g, ray.color.b), lw=2)
    top.set_aspect("equal")
    top.set_xlabel("x (m, world)")
    top.set_ylabel("y (m, world)")
    top.set_title("/scene and /tf from above (the 3-D panel's content)", fontsize=10)
    top.legend(loc="lower left", fontsize=8)
    top.autoscale_view()

    cam = fig.add_subplot(grid[0, 1])
    img = store.deserialize_cdr(client.messages["/camera/image_raw"][-1], "sensor_msgs/msg/Image")
    cam.imshow(np.asarray(img.data, dtype=np.uint8).reshape(img.height, img.width, 3), interpolation="nearest")
    cam.set_title("/camera/image_raw (cdr, ros2msg schema)", fontsize=10)
    cam.axis("off")
    t0 = min(min(v) for v in client.log_times.values())
    ranges = fig.add_subplot(grid[1, 1])
    for topic in ir:
        times = [(t - t0) * 1e-9 for t in client.log_times[topic]]
        values = [store.deserialize_cdr(raw, "sensor_msgs/msg/Range").range for raw in client.messages[topic]]
        ranges.plot(times, [v if math.isfinite(v) else np.nan for v in values], lw=1, label=topic[1:])
    ranges.set_ylabel("range (m)")
    ranges.set_title("/ps0 .. /ps7 (nothing within 7 cm: no point)", fontsize=10)
    ranges.legend(ncol=4, fontsize=7, loc="upper right")
    cmd = fig.add_subplot(grid[2, 1], sharex=ranges)
    times = [(t - t0) * 1e-9 for t in client.log_times["/cmd_vel"]]
    twists = [store.deserialize_cdr(raw, "geometry_msgs/msg/Twist") for raw in client.messages["/cmd_vel"]]
    cmd.plot(times, [t.linear.x * 10 for t in twists], label="v (0.1 m/s)")
    cmd.plot(times, [t.angular.z for t in twists], label="w (rad/s)")
    cmd.set_xlabel("receive time (s)")
    cmd.set_title("/cmd_vel", fontsize=10)
    cmd.legend(fontsize=7, loc="upper right")
    fig.suptitle("The Foxglove live view of a run (python -m epuck_bringup --foxglove): its channels as a "
                 "Foxglove client received them", fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())


def evolve_picture(file: Path) -> Path:
    """Learning curves of the shipped evolved networks (from their meta) and the held-out
    comparison `make evolve` wrote beside them."""
    import json

    from ann_core import serialize
    from matplotlib.ticker import MaxNLocator

    from ann_core.draw import clip_outlying_means
    folder = ROOT / "ann_core" / "ann_core" / "networks" / "evolved"
    fig = plt.figure(figsize=(15, 4.8))
    grid = fig.add_gridspec(2, 3, width_ratios=[1, 1, 1.1])
    axes = [fig.add_subplot(grid[:, 0]), fig.add_subplot(grid[:, 1])]
    for ax, name, title in ((axes[0], "avoidance", "layer 1: avoidance (6-6-2)"), (axes[1], "seek", "layer 2: seek (5-5-2)")):
        evo = serialize.load(folder / f"{name}.net.yml").meta["evolution"]
        curve = evo["curve"]
        g = [c[0] for c in curve]
        ax.plot(g, [c[2] for c in curve], color="tab:gray", marker=".", lw=1, label="training worlds: generation mean")
        ax.plot(g, [c[1] for c in curve], color="tab:blue", marker=".", lw=1, label="training worlds: generation best")
        ax.axhline(evo["start_fitness"], color="tab:blue", ls=":", lw=1, label="training worlds: the report's network")
        if evo.get("validation_episodes"):
            ax.plot(g, [c[5] for c in curve], color="tab:purple", ls="none", marker="x", ms=5,
                    label="validation worlds: generation best")
            ax.step([0] + g, [evo["start_validation"]] + [c[6] for c in curve], where="post", color="tab:green",
                    lw=2.2, label="validation worlds: the network kept (shipped)")
            ax.axhline(evo["start_validation"], color="tab:red", ls="--", lw=1,
                       label="validation worlds: the report's network")
        clip_outlying_means(ax, g, [c[2] for c in curve], [c[1] for c in curve] + [evo["start_fitness"]] + (
            [c[5] for c in curve] + [c[6] for c in curve] + [evo["start_validation"]]
            if evo.get("validation_episodes") else []))
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"generation ({evo['population']} candidates x {evo['episodes']} episodes)")
        ax.set_ylabel("fitness (mean score per episode)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)     # below: no line hidden
    # {controller: {"report": row, "evolved": row, "paired": epuck_eval.compare's}}: the
    # launcher's controller and the same without its reflex (there the collisions are the
    # networks' own).  Drawn: the paired differences with their 95 % intervals, each measure
    # in a unit where its difference reads as a number (rates of 99 % side by side as bars
    # would show nothing)
    table = json.loads((folder / "comparison.json").read_text())
    measures = [("success", "success, points", 100.0, +1), ("spl", "SPL x 100", 100.0, +1),
                ("collisions", "collisions per\n100 episodes", 100.0, -1)]
    titles = {"full": "the launcher's controller", "no-reflex": "without the reflex"}
    for row, c in enumerate(table):          # one panel per controller: each its own scale
        ax = fig.add_subplot(grid[row, 2])
        paired = table[c]["paired"]
        for i, (key, _, scale, better) in enumerate(measures):
            d = paired[key]
            shown = d["verdict"] != "no difference shown"
            color = ("tab:green" if (d["mean"] > 0) == (better > 0) else "tab:red") if shown else "tab:gray"
            x = d["mean"] * scale
            ax.errorbar(x, i, xerr=[[x - d["low"] * scale], [d["high"] * scale - x]], fmt="o", color=color,
                        capsize=3)
            p = f"p = {d['p']:.2f}" if d["p"] >= 0.01 else f"p = {d['p']:.0e}"
            ax.annotate(f"{x:+.2f}  ({p})", (d["high"] * scale, i), xytext=(4, 0), textcoords="offset points",
                        va="center", fontsize=7, color=color)
        ax.axvline(0, color="black", lw=0.8)
        ax.set_yticks(range(len(measures)), [label for _, label, _, _ in measures], fontsize=7)
        ax.set_ylim(len(measures) - 0.5, -0.5)
        lo, hi = ax.get_xlim()
        ax.set_xlim(lo, hi + 0.5 * (hi - lo))          # room for the numbers right of the intervals
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(True, axis="x", alpha=0.3)
        ax.set_title(f"evolved minus report: {titles.get(c, c)}", fontsize=9)
    ax.set_xlabel(f"{paired['episodes']} paired held-out episodes each, 95 % intervals\n"
                  "green: better, red: worse, grey: no difference shown", fontsize=7)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())


def _side_by_side(family: str, family_seed: int, world: int, noise_seed: int,
                  panels: tuple[tuple[str, str, dict], ...], file: Path) -> Path:
    """World `world` of a family, driven once per panel (title, controller name, make()
    keyword arguments) with the same noise seed, each as the launcher's trajectory
    picture, side by side."""
    import tempfile

    from epuck_eval.controllers import make
    from epuck_eval.episode import Outcome, command_of
    from epuck_eval.families import write_family
    from epuck_eval.targets import target_color
    from epuck_eval.figure import draw
    from epuck_sim_node.simulation import Simulation

    with tempfile.TemporaryDirectory() as tmp:
        world_file = str(write_family(Path(tmp), family, family_seed, world + 1)[world])
        images = []
        for k, (title, name, kwargs) in enumerate(panels):
            sim = Simulation(load_world(world_file), noise_seed)
            controller = make(name, target_color(sim.world.config, sim.world.config.robots[0]), **kwargs)
            out = Outcome(world=world_file, seed=noise_seed)
            while not out.observe(sim.world, round(120.0 / sim.settings.control_period), True):
                frame = sim.frame()
                sim.command(*command_of(controller, frame))
                sim.step()
            out.finish(sim.world, 0.0)
            png = Path(tmp) / f"{k}.png"
            draw(sim.world, out, png)
            images.append((title, plt.imread(png)))
    fig, axes = plt.subplots(1, len(images), figsize=(6 * len(images), 6.4))
    for ax, (title, img) in zip(axes, images):
        ax.imshow(img)
        ax.set_title(title, fontsize=11)
        ax.axis("off")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight", pad_inches=0.2)
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())


def reflex_picture(file: Path) -> Path:
    """open-10, family seed 0, world 1, noise seed 2: the report's rule and the full controller."""
    return _side_by_side("open-10", 0, 1, 2, (
        ("the report's rule (--no-reflex --seek-weight 0.1)", "ann", {"reflex": False, "seek_weight": 0.1}),
        ("the full controller (the reflex, seek weight 0.6)", "ann", {})), file)


def wall_following_picture(file: Path) -> Path:
    """behind, family seed 1, world 3, noise seed 0: the report's two layers (no wander
    layer) and the full controller, whose wander layer follows the wall to its gap."""
    return _side_by_side("behind", 1, 3, 0, (
        ("no wander layer (--controller no-wander)", "no-wander", {}),
        ("the full controller: looks around, follows the wall", "ann", {})), file)


def package_graph() -> tuple[dict[str, set[str]], dict[str, int]]:
    """{package: the workspace packages its modules import}, {package: lines of code}."""
    names = sorted(p.parent.name for p in ROOT.glob("*/package.xml"))
    deps, lines = {}, {}
    for name in names:
        files = sorted((ROOT / name / name).rglob("*.py"))
        lines[name] = sum(len(f.read_text().splitlines()) for f in files)
        found = set()
        for f in files:
            for node in ast.walk(ast.parse(f.read_text())):
                if isinstance(node, ast.Import):
                    found |= {a.name.split(".")[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    found.add(node.module.split(".")[0])
        deps[name] = (found & set(names)) - {name}
    return deps, lines


def layout_picture(file: Path) -> Path:
    """Each package a box on the floor one above the highest it imports (width ~ the root
    of its lines of code), an arrow from each package to each it imports that no path of
    other arrows already reaches (the transitive reduction); none can run up."""
    from matplotlib.patches import FancyArrowPatch, Rectangle
    deps, lines = package_graph()
    floor: dict[str, int] = {}

    def level(name: str) -> int:
        if name not in floor:
            floor[name] = 1 + max((level(d) for d in deps[name]), default=-1)
        return floor[name]

    for name in deps:
        level(name)
    top = max(floor.values())
    rows = [sorted((n for n in floor if floor[n] == f), key=lambda n: -lines[n]) for f in range(top + 1)]
    widths = [[1.05 + 2.2 * math.sqrt(lines[n] / max(lines.values())) for n in row] for row in rows]
    span = max(12.0, *(sum(w) + 0.3 * (len(w) - 1) + 0.4 for w in widths))    # the widest floor fits
    fig, ax = plt.subplots(figsize=(span, 1.25 * (top + 1) + 0.6))
    box: dict[str, tuple[float, float, float]] = {}           # name -> (x, y, width)
    for f, (row, row_widths) in enumerate(zip(rows, widths)):
        x = (span - sum(row_widths) - 0.3 * (len(row) - 1)) / 2
        for n, w in zip(row, row_widths):
            box[n] = (x, 1.25 * f, w)
            x += w + 0.3
    def reach(name: str) -> set[str]:
        return set().union(*({d} | reach(d) for d in deps[name])) if deps[name] else set()

    for n, targets in deps.items():
        x0, y0, w0 = box[n]
        implied = set().union(*(reach(d) for d in targets)) if targets else set()
        for d in targets - implied:
            x1, y1, w1 = box[d]
            ax.add_patch(FancyArrowPatch((x0 + w0 / 2, y0), (x1 + w1 / 2, y1 + 0.7), arrowstyle="-|>",
                                         mutation_scale=9, color=(0.55, 0.55, 0.6), lw=0.7, alpha=0.8,
                                         connectionstyle="arc3,rad=0.08", zorder=1))
    ros = {n for n in deps if "rclpy" in (ROOT / n / "package.xml").read_text()}
    for n, (x, y, w) in box.items():
        ax.add_patch(Rectangle((x, y), w, 0.7, fc=(0.80, 0.88, 0.97) if n in ros else (0.93, 0.90, 0.80),
                               ec=(0.3, 0.3, 0.35), lw=1, zorder=2))
        ax.text(x + w / 2, y + 0.44, n, ha="center", va="center", fontsize=9, weight="bold", zorder=3)
        ax.text(x + w / 2, y + 0.18, f"{lines[n]:,} lines", ha="center", va="center", fontsize=7.5, zorder=3)
    ax.add_patch(Rectangle((0.1, 1.25 * top + 0.95), 0.3, 0.2, fc=(0.80, 0.88, 0.97), ec=(0.3, 0.3, 0.35)))
    ax.text(0.5, 1.25 * top + 1.05, "uses ROS (rclpy)", va="center", fontsize=8)
    ax.add_patch(Rectangle((2.3, 1.25 * top + 0.95), 0.3, 0.2, fc=(0.93, 0.90, 0.80), ec=(0.3, 0.3, 0.35)))
    ax.text(2.7, 1.25 * top + 1.05, "no ROS", va="center", fontsize=8)
    ax.text(4.0, 1.25 * top + 1.05, "an arrow A -> B: A imports B (arrows that other arrows imply left out); none runs up",
            va="center", fontsize=8)
    ax.set_xlim(0, span)
    ax.set_ylim(-0.2, 1.25 * top + 1.3)
    ax.axis("off")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())


def main() -> int:
    demo = ROOT / "out" / "demo" / "trajectory.png"
    if not demo.is_file():
        print(f"error: {demo}: run `make demo` first", file=sys.stderr)
        return 2
    shutil.copyfile(demo, DOCS / "run.png")
    subprocess.run([sys.executable, "-m", "ann_core", "show", str(ROOT / "ann_core" / "ann_core" / "networks" / "avoidance.net.yml"),
                    "--png", str(DOCS / "avoidance-network.png")], check=True, stdout=subprocess.DEVNULL)
    simulator_picture(DOCS / "simulator.png")
    live_view_picture(DOCS / "live-view.png")
    viewer_picture(DOCS / "viewer.png")
    evolve_picture(DOCS / "evolve.png")
    reflex_picture(DOCS / "reflex.png")
    wall_following_picture(DOCS / "wall-following.png")
    layout_picture(DOCS / "layout.png")
    for name in ("run.png", "avoidance-network.png", "simulator.png", "live-view.png", "viewer.png", "evolve.png", "reflex.png",
                 "wall-following.png", "layout.png"):
        print(f"drew docs/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
