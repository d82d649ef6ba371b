"""Where the tests find MuJoCo Menagerie's CF2 and X2 (shared/menagerie beside the checkout), and a skip mark for a
machine without them."""

from __future__ import annotations

from pathlib import Path

import pytest

MENAGERIE = Path(__file__).resolve().parents[3] / "shared" / "menagerie"
if not MENAGERIE.is_dir():
    MENAGERIE = Path("/work/shared/menagerie")
needs_menagerie = pytest.mark.skipif(not MENAGERIE.is_dir(), reason="no Menagerie copy on this machine")
