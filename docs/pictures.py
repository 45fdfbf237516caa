"""`make docs`: draw the README's pictures from the current code.

  docs/run.png               the trajectory picture of `make demo` (copied from out/demo/)
  docs/avoidance-network.png `python -m ann_core show ... --png`
  docs/simulator.png         the default world from above after a few steps, and the camera image
"""
from __future__ import annotations

import io
import shutil
import subprocess
import sys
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


def main() -> int:
    demo = ROOT / "out" / "demo" / "trajectory.png"
    if not demo.is_file():
        print(f"error: {demo}: run `make demo` first", file=sys.stderr)
        return 2
    shutil.copyfile(demo, DOCS / "run.png")
    subprocess.run([sys.executable, "-m", "ann_core", "show", str(ROOT / "ann_core" / "networks" / "avoidance.net.yml"),
                    "--png", str(DOCS / "avoidance-network.png")], check=True, stdout=subprocess.DEVNULL)
    simulator_picture(DOCS / "simulator.png")
    for name in ("run.png", "avoidance-network.png", "simulator.png"):
        print(f"drew docs/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
