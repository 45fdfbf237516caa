"""The Foxglove layout that opens the live view ready to look at (docs/foxglove_layout.json).

    python -m epuck_viz.foxglove_layout [FILE]     # writes it (default: print it)

Left, a 3-D panel on `world` with the scene and the transforms; right, the camera image,
the eight IR ranges and the command (v, w) over time.  Built with foxglove.layouts; in
Foxglove: Layouts -> Import from file.
"""
from __future__ import annotations

import json
import sys

import foxglove.layouts as fl

from epuck_common import frames, topics
from epuck_common.epuck import IR_NAMES
from epuck_viz.live_view import SCENE_TOPIC, TF_TOPIC
from safeio import atomic


def layout(namespace: str = "") -> fl.Layout:
    ns = namespace.rstrip("/")
    three_d = fl.ThreeDeePanel(title="arena (world)", config=fl.ThreeDeeConfig(
        fixed_frame=frames.WORLD, follow_tf=frames.WORLD, follow_mode="follow-none",
        topics={SCENE_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True)},
        transforms={f: fl.BaseRendererLayerSettingsTransform(visible=True) for f in (frames.BASE_LINK, frames.ODOM)}))
    image = fl.ImagePanel(title="camera", config=fl.ImageConfig(image_mode=fl.ImageModeConfig(
        image_topic=f"{ns}/{topics.CAMERA_IMAGE}", calibration_topic=f"{ns}/{topics.CAMERA_INFO}")))
    ranges = fl.PlotPanel(title="IR ranges (m)", config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=f"{ns}/{topics.IR[n]}.range", label=n) for n in IR_NAMES]))
    command = fl.PlotPanel(title="cmd_vel", config=fl.PlotConfig(paths=[
        fl.PlotSeries(value=f"{ns}/{topics.CMD_VEL}.linear.x", label="v (m/s)"),
        fl.PlotSeries(value=f"{ns}/{topics.CMD_VEL}.angular.z", label="w (rad/s)")]))
    right = fl.SplitContainer(direction="column", items=[
        fl.SplitItem(proportion=1, content=image), fl.SplitItem(proportion=1, content=ranges),
        fl.SplitItem(proportion=1, content=command)])
    return fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=2, content=three_d), fl.SplitItem(proportion=1, content=right)]))


def studio_layout(namespace: str = "", extent: float = 1.0) -> dict:
    """The same panels in the layout format of the app `epuck_viz.viewer` hosts (Foxglove
    Studio 1.x, also Lichtblick's): `configById` (panel id -> its config) and a mosaic of
    splits.  `extent`: the arena's size in m, for the 3-D camera's distance."""
    ns = namespace.rstrip("/")
    every = {"enabled": True, "timestampMethod": "receiveTime"}
    config = {
        "3D!arena": {"followTf": frames.WORLD, "followMode": "follow-none",
                     "topics": {SCENE_TOPIC: {"visible": True}},
                     # frames as small unlabelled axes: the e-puck is 7 cm across
                     "scene": {"transforms": {"showLabel": False, "axisScale": 0.04, "lineWidth": 0.5}},
                     "cameraState": {"distance": 2.0 * extent, "perspective": True, "phi": 40, "thetaOffset": 0,
                                     "target": [0, 0, 0], "targetOffset": [0, 0, 0],
                                     "targetOrientation": [0, 0, 0, 1], "fovy": 45, "near": 0.01, "far": 100}},
        "ImageViewPanel!camera": {"cameraTopic": f"{ns}/{topics.CAMERA_IMAGE}"},
        "Plot!ranges": {"title": "IR ranges (m)", "showLegend": True, "legendDisplay": "left", "sidebarDimension": 90,
                        "paths": [{"value": f"{ns}/{topics.IR[n]}.range", "label": n, **every} for n in IR_NAMES]},
        "RawMessages!cmd_vel": {"topicPath": f"{ns}/{topics.CMD_VEL}"},
    }
    right = {"direction": "column", "first": "ImageViewPanel!camera", "splitPercentage": 34,
             "second": {"direction": "column", "first": "Plot!ranges", "second": "RawMessages!cmd_vel"}}
    return {"configById": config, "globalVariables": {}, "userNodes": {}, "linkedGlobalVariables": [],
            "playbackConfig": {"speed": 1}, "layout": {"direction": "row", "first": "3D!arena",
                                                        "second": right, "splitPercentage": 58}}


def layout_json(namespace: str = "") -> str:
    """Indented, so that the file reads well and diffs well."""
    return json.dumps(json.loads(layout(namespace).to_json()), indent=2) + "\n"


def topics_named(document) -> set[str]:
    """Every topic a layout document refers to (panels' topics and plot paths)."""
    found: set[str] = set()

    def walk(node):
        if isinstance(node, dict):
            for k, v in node.items():
                if k in ("imageTopic", "calibrationTopic", "cameraTopic", "topicPath") and v:
                    found.add(v)
                elif k == "topics" and isinstance(v, dict):
                    found.update(v)
                elif k == "value" and isinstance(v, str) and v.startswith("/"):
                    found.add(v.split(".")[0])
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)
    walk(document)
    return found | {TF_TOPIC}


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    text = layout_json()
    if args:
        print(f"wrote {atomic.write_text(args[0], text)}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
