"""Shell completion as bash calls it: bash splits `vehicle=c` at '=' into 'vehicle', '=' and 'c'."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest


@pytest.mark.parametrize(
    ("words", "current", "expected"),
    [
        ("wavelander train vehicle = c", 4, ["cf2", "cf2_realistic"]),
        ("wavelander train vehicle = ", 4, ["cf2", "cf2_realistic", "x2", "x2_realistic"]),
        ("wavelander eval wave = 6", 4, ["60deg"]),
    ],
)
def test_bash_split_words_complete_the_option(words: str, current: int, expected: list[str]) -> None:
    env = {**os.environ, "_WAVELANDER_COMPLETE": "complete_bash", "COMP_WORDS": words, "COMP_CWORD": str(current)}
    result = subprocess.run([sys.executable, "-m", "wavelander"], env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == expected
