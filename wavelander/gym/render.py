"""`render_mode="rgb_array"` frames of a landing, drawn from its 1-D state with NumPy alone (no renderer needed):
the pad as a line tilted by the pad tilt, the UAV as a block at its height above the pad's centre. For MuJoCo
video of a flown policy, `wavelander render` is the tool; these frames are for recording wrappers and quick looks.
"""

from __future__ import annotations

import numpy as np

SIZE = 96
"""Frame width and height in pixels."""
HEIGHT_RANGE_M = 2.0
"""The height shown from the pad to the frame's top."""
PAD_ROW = SIZE - 16
"""Pixel row of the pad's centre."""
SKY, PAD, UAV = (200, 225, 245), (60, 60, 70), (200, 40, 40)


def landing_frame(height: float, tilt: float) -> np.ndarray:
    """One [SIZE, SIZE, 3] uint8 frame of a UAV `height` m above a pad tilted by `tilt` rad."""
    frame = np.empty((SIZE, SIZE, 3), dtype=np.uint8)
    frame[:] = SKY
    columns = np.arange(SIZE)
    offset = columns - SIZE / 2
    pad_rows = np.round(PAD_ROW - np.tan(tilt) * offset).astype(int)
    for thickness in range(3):
        rows = np.clip(pad_rows + thickness, 0, SIZE - 1)
        frame[rows, columns] = PAD
    pixels_per_m = (PAD_ROW - 8) / HEIGHT_RANGE_M
    row = int(np.clip(round(PAD_ROW - 5 - height * pixels_per_m), 0, SIZE - 5))
    frame[row : row + 5, SIZE // 2 - 8 : SIZE // 2 + 8] = UAV
    return frame
