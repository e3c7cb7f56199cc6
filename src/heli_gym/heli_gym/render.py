"""A small picture of one vehicle's flight for ``render_mode="rgb_array"``: on the left
the track seen from above (north up, east right, the target a cross, the last positions
a trail, 10 m from the centre to the edge), on the right an attitude indicator (the
horizon tilted by the roll and moved by the pitch, 1 px per degree at the default size)."""
from __future__ import annotations

import math

import numpy as np

#: Size of each of the two panels [px], and the half-width of the top view [m].
PANEL, VIEW = 96, 10.0
SKY, GROUND = (90, 150, 220), (150, 110, 60)


def _dot(image, row: float, col: float, color, radius: int = 1) -> None:
    r, c = int(round(row)), int(round(col))
    image[max(r - radius, 0):max(r + radius + 1, 0), max(c - radius, 0):max(c + radius + 1, 0)] = color


def top_view(trail_ned, target_ned, centre_ned) -> np.ndarray:
    """The track panel (PANEL x PANEL x 3, uint8) around ``centre_ned`` [m]."""
    image = np.full((PANEL, PANEL, 3), 245, dtype=np.uint8)
    scale = PANEL / (2.0 * VIEW)

    def pixel(p):
        return (PANEL / 2 - (p[0] - centre_ned[0]) * scale,
                PANEL / 2 + (p[1] - centre_ned[1]) * scale)
    image[PANEL // 2, :] = image[:, PANEL // 2] = 225
    for p in trail_ned:
        row, col = pixel(p)
        _dot(image, row, col, (40, 40, 40), 0)
    row, col = pixel(target_ned)
    for k in range(-3, 4):
        _dot(image, row + k, col, (200, 30, 30), 0)
        _dot(image, row, col + k, (200, 30, 30), 0)
    if len(trail_ned):
        row, col = pixel(trail_ned[-1])
        _dot(image, row, col, (20, 20, 160), 1)
    return image


def attitude_indicator(roll: float, pitch: float) -> np.ndarray:
    """The attitude panel (PANEL x PANEL x 3, uint8) for ``roll`` and ``pitch`` [rad]."""
    rows, cols = np.mgrid[0:PANEL, 0:PANEL].astype(float)
    x, y = cols - PANEL / 2, PANEL / 2 - rows           # right and up from the centre
    # the horizon through (0, pitch in px) tilted by -roll: ground below it
    offset = -math.degrees(pitch) * PANEL / 96.0
    below = y * math.cos(roll) - x * math.sin(roll) < offset
    image = np.empty((PANEL, PANEL, 3), dtype=np.uint8)
    image[:] = SKY
    image[below] = GROUND
    image[PANEL // 2, PANEL // 2 - 12:PANEL // 2 + 13] = (255, 220, 0)   # the aircraft
    return image


def frame(trail_ned, target_ned, centre_ned, roll: float, pitch: float) -> np.ndarray:
    """Both panels side by side (PANEL x 2 PANEL x 3, uint8)."""
    return np.concatenate([top_view(trail_ned, target_ned, centre_ned),
                           attitude_indicator(roll, pitch)], axis=1)
