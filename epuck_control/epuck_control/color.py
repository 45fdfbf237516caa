"""Camera image -> the seek network's inputs, as in the report (no ROS here).

For green the report computes, per pixel, V = G - (R + B) / 2, keeps the maximum V of
each image column, then the maximum over each of 5 runs of consecutive columns.  For a
target colour t in RGB (0..1) the same idea is V = p . w with
    w = t / sum(t) - (1 - t) / sum(1 - t),
the mean of the channels the colour has minus the mean of those it lacks: green (0, 1, 0)
gives exactly the report's formula, red R - (G + B) / 2, yellow (R + G) / 2 - B.
The 5 values are made binary like the training inputs: 1 where V exceeds a threshold.
"""
from __future__ import annotations

import functools

import numpy as np

SECTORS = 5
DEFAULT_THRESHOLD = 100.0      # V in 0..255 units: the green block reads 125..180, floor and walls ~0
DEFAULT_COLOR = "green"          # what the seek and wander layers look for unless told otherwise
TARGET_COLORS = {
    "green": (0.0, 1.0, 0.0), "red": (1.0, 0.0, 0.0), "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0), "cyan": (0.0, 1.0, 1.0), "magenta": (1.0, 0.0, 1.0),
}
# Channel order of each accepted encoding, and its bytes per pixel.
ENCODINGS = {"rgb8": ((0, 1, 2), 3), "bgr8": ((2, 1, 0), 3), "rgba8": ((0, 1, 2), 4), "bgra8": ((2, 1, 0), 4)}


class ImageError(ValueError):
    pass


def parse_color(text: str) -> np.ndarray:
    """'green' or 'r,g,b' (0..1) -> (3,)."""
    if text in TARGET_COLORS:
        return np.array(TARGET_COLORS[text])
    try:
        rgb = np.array([float(x) for x in text.split(",")])
    except ValueError:
        rgb = np.array([])
    if rgb.shape != (3,) or not np.all((rgb >= 0) & (rgb <= 1)):
        raise ValueError(f"target colour '{text}': give one of {', '.join(TARGET_COLORS)} or 'r,g,b' in 0..1")
    return rgb


def color_problem(text: str, threshold: float = DEFAULT_THRESHOLD) -> str | None:
    """Why `text` cannot be sought (a parameter check), or None.  Beside a malformed colour:
    one whose V can never exceed the threshold (a pixel's V is at most 255 times the sum of
    the positive weights: grey gives none, a pale colour too little), so the target would
    never be in view."""
    try:
        w = color_weights(parse_color(text))
    except ValueError as err:
        return str(err)
    v_max = 255.0 * float(w[w > 0].sum())
    if v_max <= threshold:
        return (f"target colour '{text}': no pixel's V can exceed the threshold {threshold:g} "
                f"(at most {v_max:.0f}): the target would never be in view")
    return None


def color_weights(target: np.ndarray) -> np.ndarray:
    """(3,) w such that V = rgb . w (see the module doc)."""
    t = np.asarray(target, dtype=float)
    if t.sum() <= 0 or (1 - t).sum() <= 0:
        raise ValueError("the target colour must have some channels and lack others (not black or white)")
    return t / t.sum() - (1 - t) / (1 - t).sum()


def image_rgb(msg, warn) -> np.ndarray | None:
    """A sensor_msgs/Image as (height, width, 3) uint8 RGB, or None after warn(why) for a
    malformed one (the camera nodes' shared first step)."""
    try:
        return to_rgb(msg.data, msg.width, msg.height, msg.step, msg.encoding)
    except ImageError as err:
        warn(str(err))
        return None


def to_rgb(data: bytes, width: int, height: int, step: int, encoding: str) -> np.ndarray:
    """Image message fields -> (height, width, 3) uint8 RGB; ImageError when they disagree."""
    if encoding not in ENCODINGS:
        raise ImageError(f"encoding '{encoding}' is not one of {', '.join(ENCODINGS)}")
    order, bpp = ENCODINGS[encoding]
    if width <= 0 or height <= 0 or step < width * bpp:
        raise ImageError(f"step {step} is too small for width {width} in {encoding}")
    if len(data) != step * height:
        raise ImageError(f"data has {len(data)} bytes, expected step {step} x height {height} = {step * height}")
    rows = np.frombuffer(bytes(data), dtype=np.uint8).reshape(height, step)
    # a view, not a copy: the channels in RGB order are a slice (0:3, or 2, 1, 0 backwards)
    channels = slice(0, 3) if order == (0, 1, 2) else slice(2, None, -1)
    return rows[:, : width * bpp].reshape(height, width, bpp)[:, :, channels]


def target_value(rgb: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(H, W) V = rgb . weights of every pixel: how much of the target colour it shows."""
    return rgb.astype(float) @ weights


def sector_values(rgb: np.ndarray, weights: np.ndarray, sectors: int = SECTORS) -> np.ndarray:
    """(sectors,) max V over each run of consecutive columns, left to right.  An image
    narrower than `sectors` columns leaves some runs empty: they see nothing (-inf)."""
    return sector_max(target_value(rgb, weights).max(axis=0), sectors)


def sector_max(columns: np.ndarray, sectors: int = SECTORS) -> np.ndarray:
    """(sectors,) the maxima of `sectors` runs of consecutive entries of `columns` (W,), the
    runs as np.array_split cuts them (the first W % sectors one longer), -inf for an empty one."""
    if len(columns) < sectors:
        return np.array([part.max() if part.size else -np.inf for part in np.array_split(columns, sectors)])
    return np.maximum.reduceat(columns, _run_starts(len(columns), sectors))


@functools.lru_cache(maxsize=None)
def _run_starts(w: int, sectors: int) -> np.ndarray:
    size, extra = divmod(w, sectors)
    return np.array([k * size + min(k, extra) for k in range(sectors)])


def binary_inputs(rgb: np.ndarray, weights: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> np.ndarray:
    return binary_of(target_value(rgb, weights), threshold)


def binary_of(V: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> np.ndarray:
    """binary_inputs from the image's (H, W) V."""
    return (sector_max(V.max(axis=0)) > threshold).astype(float)


def in_view(rgb: np.ndarray, weights: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> bool:
    """Some sector of the image sees the target (any of binary_inputs is 1): some pixel's V
    is above the threshold, since the sectors cover every column."""
    return bool(target_value(rgb, weights).max() > threshold) if rgb.size else False


NEAR_FILL = 0.7                # a column is filled by the target when this share of its rows is
AHEAD = (0.25, 0.75)           # the central half of the image's columns


def fill_ahead(rgb: np.ndarray, weights: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> float:
    """0..1: the share of the central half of the image's columns that the target colour
    fills (in at least NEAR_FILL of their rows).  The target block is 5 cm tall and the
    camera 2.8 cm above the floor: it fills a column only from about 9 cm away, where the
    front IR sensors start to see it, so this is "the target is near, ahead"."""
    return fill_ahead_of(target_value(rgb, weights), threshold)


def fill_ahead_of(V: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> float:
    """fill_ahead from the image's (H, W) V."""
    h, w = V.shape
    if h == 0:
        return 0.0
    filled = np.count_nonzero(V > threshold, axis=0) / h >= NEAR_FILL    # (W,), as .mean(axis=0)
    lo, hi = int(round(AHEAD[0] * w)), int(round(AHEAD[1] * w))
    return np.count_nonzero(filled[lo:hi]) / (hi - lo) if hi > lo else 0.0
