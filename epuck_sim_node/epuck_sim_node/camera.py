"""The e-puck camera, rendered by casting one ray per image column.

For column c the ray leaves the camera at angle a_c (positive to the left; column 0 is the
image's left edge) through the centre of that pixel column of a pinhole camera with the
e-puck's horizontal field of view.  Where it hits an object at distance d, the object's
depth along the optical axis is z = d cos(a_c); an object spanning heights [0, h] above
the floor then covers the rows

    row(height) = cy - f * (height - camera_height) / z,    f = (W / 2) / tan(fov / 2)

so it shrinks with distance; rows above it show the background colour, rows below the
floor colour.  Pixel rows count from the top (image convention).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from epuck_common import epuck


def to_uint8(rgb: np.ndarray) -> np.ndarray:
    """0..1 floats -> 0..255 uint8, rounded to the nearest (np.clip's Python wrapper costs
    more than the two ufuncs on a palette this small)."""
    return np.minimum(np.maximum(np.rint(rgb * 255.0), 0.0), 255.0).astype(np.uint8)


@dataclass(frozen=True)
class CameraModel:
    width: int = epuck.CAMERA_WIDTH
    height: int = epuck.CAMERA_HEIGHT
    fov: float = epuck.CAMERA_FOV
    x: float = epuck.CAMERA_POSITION[0]      # m, body frame
    z: float = epuck.CAMERA_POSITION[2]      # m above the floor

    def __post_init__(self) -> None:
        # frozen dataclass: cached arrays set through object.__setattr__
        object.__setattr__(self, "_row_centres", np.arange(self.height)[:, None] + 0.5)
        object.__setattr__(self, "_object_index", (2 + np.arange(self.width))[None, :])

    @property
    def focal_px(self) -> float:
        return (self.width / 2) / np.tan(self.fov / 2)

    def column_angles(self) -> np.ndarray:
        """(width,) ray angle of each column, rad, positive to the left."""
        offsets = (self.width / 2) - (np.arange(self.width) + 0.5)      # pixels left of centre
        return np.arctan(offsets / self.focal_px)

    def rows(self, depth: np.ndarray, top: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(width,) the image rows where each column's object starts and ends (fractional)."""
        cy = self.height / 2
        f = self.focal_px
        # depth >= CAMERA_NEAR where something was hit and inf elsewhere, so a column that
        # sees nothing gets row_top = row_bottom = cy (no object rows) without a test.
        return cy - f * (top - self.z) / depth, cy + f * self.z / depth

    def render(self, depth: np.ndarray, top: np.ndarray, color: np.ndarray,
               floor: np.ndarray, background: np.ndarray, as_float: bool = True) -> np.ndarray:
        """The image (height, width, 3) in 0..1 floats, or (`as_float` false) as uint8
        0..255, converted once per palette entry instead of once per pixel.

        depth (width,): depth of the hit along the optical axis, at least CAMERA_NEAR, inf
        where nothing was hit; top (width,): height of the object hit (m); color (width, 3):
        its colour (top and color of a column that hit nothing are not used).
        """
        row_top, row_bottom = self.rows(depth, top)
        rows = self._row_centres                                      # (height, 1)
        # Each pixel indexes a palette: 0 background, 1 floor, 2 + c the object of column c
        # (one 2-D index and one take: much cheaper than broadcasting over the RGB axis).
        index = np.where((rows >= row_top) & (rows < row_bottom), self._object_index,
                         (rows >= row_bottom).view(np.int8))
        palette = np.concatenate([background[None, :], floor[None, :], color])
        return palette.take(index, axis=0) if as_float else to_uint8(palette).take(index, axis=0)
