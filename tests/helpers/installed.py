"""A non-editable install, as a user's `pip install .` makes it, in a venv of its own that borrows this session's
other packages (no downloads): its site-packages reads this session's as a plain path line, so this session's
editable-install hook (a .pth of its own there) never runs in it."""

from __future__ import annotations

import subprocess
import sys
import sysconfig
from pathlib import Path


def install_non_editable(source: Path, folder: Path) -> Path:
    """`pip install --no-deps source` (a folder or an sdist) into a new venv at folder; returns its python."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(folder)], check=True, timeout=120)
    python = folder / ("Scripts" if sys.platform == "win32" else "bin") / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    (Path(site) / "borrowed.pth").write_text(sysconfig.get_path("purelib") + "\n")
    pip = [sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet", "--no-deps"]
    subprocess.run([*pip, "--no-build-isolation", str(source)], check=True, capture_output=True, timeout=600)
    return python
