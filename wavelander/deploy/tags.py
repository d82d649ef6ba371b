"""tag36h11 bitmaps generated from the family's code table, so that no third-party image ships with wavelander.

The codes and bit layout are those of AprilRobotics/apriltag's tag36h11.c (BSD 2-clause, (C) 2013-2016 The
Regents of The University of Michigan); only the few ids wavelander uses are kept here. A tag is a 10 x 10 grid of
cells: a white outer ring, a black ring, and 6 x 6 data cells; bit i of the 36-bit code (most significant first)
is white when set and sits at (x, y) = BIT_XY[i] counted from the black ring's top-left cell.
"""

from __future__ import annotations

import numpy as np

CODES = {0: 0x0000000D7E00984B, 1: 0x0000000DDA664CA7, 2: 0x0000000DC4A1C821, 3: 0x0000000E17B470E9}
"""tag36h11 codes of ids 0-3."""
BIT_XY = (
    (1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (2, 2), (3, 2), (4, 2), (3, 3),
    (6, 1), (6, 2), (6, 3), (6, 4), (6, 5), (5, 2), (5, 3), (5, 4), (4, 3),
    (6, 6), (5, 6), (4, 6), (3, 6), (2, 6), (5, 5), (4, 5), (3, 5), (4, 4),
    (1, 6), (1, 5), (1, 4), (1, 3), (1, 2), (2, 5), (2, 4), (2, 3), (3, 4),
)  # fmt: skip
"""Cell of each code bit inside the 8 x 8 black-bordered square (tag36h11.c's bit_x, bit_y)."""
TOTAL_CELLS = 10
"""Cells across the whole tag, white ring included."""
BORDER_CELLS = 8
"""Cells across the black square whose edge is the tag size of a pose estimate."""


def tag_cells(tag_id: int) -> np.ndarray:
    """[10, 10] uint8 cells of a tag36h11 id, 255 white and 0 black, row 0 at the top of the printed tag."""
    if tag_id not in CODES:
        raise ValueError(f"tag36h11 id {tag_id} is not in wavelander's table (ids {sorted(CODES)})")
    cells = np.full((TOTAL_CELLS, TOTAL_CELLS), 255, dtype=np.uint8)
    cells[1:9, 1:9] = 0
    code = CODES[tag_id]
    for i, (x, y) in enumerate(BIT_XY):
        if code >> (35 - i) & 1:
            cells[1 + y, 1 + x] = 255
    return cells


def tag_image(tag_id: int, pixels_per_cell: int) -> np.ndarray:
    """[H, W] uint8 image of a tag, each cell a square of pixels_per_cell pixels."""
    return np.kron(tag_cells(tag_id), np.ones((pixels_per_cell, pixels_per_cell), dtype=np.uint8))
