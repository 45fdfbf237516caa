"""The live view in a real Foxglove-protocol app (Foxglove Studio's web bundle, from npm) in a
real browser (Debian's Chromium, headless, driven by Playwright), connected to a running
launcher: its panels show the robot's camera, the scene, a range and cmd_vel."""
from __future__ import annotations

import io
import re
import time

import numpy as np
import pytest

from epuck_sim_node.world_config import load_world
from epuck_viz import viewer
from launch_helpers import Launched
from safeio.errors import InputError

FOLDER = viewer.default_dir()


def why_not() -> str | None:
    """Why the viewer cannot be opened on this machine, or None."""
    try:
        viewer.chromium()
    except InputError as err:
        return str(err)
    return None if viewer.installed(FOLDER) else \
        f"the viewer app is not in {FOLDER} (python -m epuck_viz.viewer --install needs npm)"


WHY_NOT = why_not()
pytestmark = pytest.mark.skipif(WHY_NOT is not None, reason=WHY_NOT or "")


def _panel(page, panel_id: str):
    """The panel of the layout's `panel_id` (foxglove_layout.studio_layout's keys)."""
    return page.locator(f'[data-testid="panel-mouseenter-container {panel_id}"]')


def _panel_pixels(page, panel_id: str) -> np.ndarray:
    """The RGB pixels (h, w, 3) the panel shows."""
    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(_panel(page, panel_id).screenshot())).convert("RGB")).astype(int)


def _near(pixels: np.ndarray, rgb, tol: int = 12) -> int:
    return int((np.abs(pixels - np.asarray(rgb)).max(axis=2) <= tol).sum())


def _rows_with_rates(text: str) -> dict[str, float]:
    """The sidebar's topic list: topic -> the rate the app receives it at (subscribed ones only)."""
    return {m.group(1): float(m.group(2)) for m in re.finditer(r"^(/\S+)\n\S+\n\d+\n([\d.]+) Hz$", text, re.M)}


def test_the_app_shows_the_camera_the_scene_a_range_and_cmd_vel():
    pytest.importorskip("playwright")
    run = Launched("--rtf", "1.0", "--foxglove", "0")
    try:
        port = int(run.wait_for(r"Foxglove live view: ws://127\.0\.0\.1:(\d+)").group(1))
        run.wait_for("every node is up")
        with viewer.ViewerServer(FOLDER, port=0).started() as server, \
                viewer.headless_page(server.url(f"ws://127.0.0.1:{port}")) as page:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                rates = _rows_with_rates(page.inner_text("body"))
                if {"/scene", "/camera/image_raw", "/ps0", "/cmd_vel"} <= set(rates):
                    break
                time.sleep(0.5)
            assert {"/scene", "/camera/image_raw", "/ps0", "/cmd_vel"} <= set(rates), rates
            assert rates["/camera/image_raw"] > 5 and rates["/cmd_vel"] > 5
            assert "/sim/collisions" not in rates       # what no panel shows is not subscribed
            time.sleep(2.0)
            viewer.dismiss_tooltip(page)
            raw = _panel(page, "RawMessages!cmd_vel").inner_text()
            assert "geometry_msgs/msg/Twist" in raw and "linear" in raw and "angular" in raw
            world = load_world(None)
            floor, sky = ([round(255 * c) for c in rgb] for rgb in (world.floor_color, world.background_color))
            camera = _panel_pixels(page, "ImageViewPanel!camera")
            assert _near(camera, floor) + _near(camera, sky) > 1000      # the simulator's image, drawn
            arena = _panel_pixels(page, "3D!arena")
            assert _near(arena, (255, 255, 255), 1) < arena.shape[0] * arena.shape[1] * 0.9
            greenish = (arena[..., 1] > arena[..., 0] + 60) & (arena[..., 1] > arena[..., 2] + 60)
            assert greenish.sum() > 300                        # the green target block, in 3-D
            plot = _panel(page, "Plot!ranges").inner_text()
            assert all(n in plot for n in ("ps0", "ps7"))
    finally:
        assert run.stop() == 0
