"""A restored run (`--config <run>/config.yaml`, `resume=`) whose overrides.txt was edited or emptied says it was an
edit, not a changed preset, and keeps the run's own output_dir."""

from __future__ import annotations

from pathlib import Path

import yaml
from typer.testing import CliRunner
from wavelander.cli.main import app


def _run(tmp_path: Path) -> Path:
    where = [f"output_dir={tmp_path / 'runs'}", "tracking.enabled=false"]
    result = CliRunner().invoke(app, ["waves", "--seeds", "2", "--duration", "1", "wave=40deg", *where])
    assert result.exit_code == 0, result.output
    (folder,) = (tmp_path / "runs" / "waves").iterdir()
    return folder


def _restored(folder: Path):
    result = CliRunner().invoke(app, ["eval", "--config", str(folder / "config.yaml"), "--dry-run"])
    assert result.exit_code == 0, result.output
    return yaml.safe_load(result.stdout), result.stderr


def test_an_edited_or_emptied_overrides_txt_is_named_an_edit_and_the_output_dir_is_kept(tmp_path: Path) -> None:
    folder = _run(tmp_path)
    config, notes = _restored(folder)
    assert "was edited" not in notes and config["wave"]["name"] == "40deg"
    overrides = folder / "overrides.txt"
    overrides.write_text(overrides.read_text().replace("wave=40deg", "wave=60deg"))
    config, notes = _restored(folder)
    assert f"note: {folder}/overrides.txt was edited since the run wrote it" in notes
    assert "wave" in notes and config["wave"]["name"] == "60deg"
    overrides.write_text("")
    config, notes = _restored(folder)
    assert f"note: {folder}/overrides.txt was edited since the run wrote it" in notes
    assert config["output_dir"] == str(tmp_path / "runs")
