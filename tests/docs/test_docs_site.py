"""The documentation site: it builds with warnings as errors, the README is a front page whose links resolve, and
every code block of the pages a user follows runs here or is marked illustrative (`<!-- illustrative -->` on the
line before it): a walkthrough whose command no longer composes fails this test, not the user."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner
from wavelander.cli.main import app

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
FOLLOWED = sorted(
    [*DOCS.glob("walkthroughs/*.md"), *DOCS.glob("how-to/*.md"), DOCS / "getting-started" / "quickstart.md"]
)
"""The pages a user copies commands from."""
MARKER = "<!-- illustrative -->"
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```", re.MULTILINE | re.DOTALL)
OUTPUT_LANGUAGES = ("", "text")
"""Blocks without a language are diagrams or printed output, not code to run."""


def code_blocks(page: Path) -> list[tuple[str, str, bool]]:
    """(language, code, illustrative) of every fenced block of a page, in order."""
    text = page.read_text()
    blocks = []
    for match in FENCE.finditer(text):
        before = text[: match.start()].rstrip().splitlines()
        blocks.append((match.group(1), match.group(2), bool(before) and before[-1].strip() == MARKER))
    return blocks


def command_lines(code: str) -> list[list[str]]:
    """The `wavelander ...` commands of a shell block, continuation lines joined, comments dropped."""
    joined = code.replace("\\\n", " ")
    return [shlex.split(line, comments=True)[1:] for line in joined.splitlines() if line.startswith("wavelander ")]


def test_the_followed_pages_have_runnable_blocks_or_say_they_are_illustrative() -> None:
    assert len(FOLLOWED) >= 10, FOLLOWED
    unmarked = [
        (page.name, language)
        for page in FOLLOWED
        for language, _, illustrative in code_blocks(page)
        if not illustrative and language not in (*OUTPUT_LANGUAGES, "bash", "python")
    ]
    assert unmarked == [], "mark these blocks illustrative or make them bash/python that runs"
    runnable = [block for page in FOLLOWED for block in code_blocks(page) if not block[2]]
    assert sum(language == "bash" for language, _, _ in runnable) >= 8


@pytest.mark.parametrize("page", FOLLOWED, ids=lambda page: f"{page.parent.name}/{page.name}")
def test_every_unmarked_block_runs(
    page: Path, tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Python blocks run as written; every `wavelander` line composes and passes the run's checks (--dry-run)."""
    monkeypatch.chdir(tmp_path)
    for language, code, illustrative in code_blocks(page):
        if illustrative:
            continue
        if language == "python":
            run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
            assert run.returncode == 0, f"{page.name}: python block failed\n{code}\n{run.stderr[-2000:]}"
        elif language == "bash":
            for args in command_lines(code):
                dry = args if "--dry-run" in args else [*args, "--dry-run"]
                result = CliRunner().invoke(app, [*dry, *isolated])
                assert result.exit_code == 0, f"{page.name}: wavelander {shlex.join(args)}\n{result.output[-2000:]}"


def test_the_site_builds_with_warnings_as_errors(tmp_path: Path) -> None:
    site = tmp_path / "site"
    build = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert build.returncode == 0, build.stderr[-3000:]
    quickstart = (site / "getting-started" / "quickstart" / "index.html").read_text()
    assert "theta_td_cdf.png" in quickstart and (site / "assets" / "quickstart" / "theta_td_cdf.png").is_file()
    api = (site / "reference" / "api" / "index.html").read_text()
    for documented in ("make_sb3_vec_env", "load_policy", "register", "EnvConfig", "observation"):
        assert documented in api, documented
    for section in ("concepts", "walkthroughs", "how-to", "faq", "changelog", "contributing", "experiments"):
        assert any((site / section).iterdir()) if (site / section).is_dir() else (site / section).exists(), section


def test_the_readme_is_a_front_page_whose_links_resolve() -> None:
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 150
    links = re.findall(r"\]\(([^)#]+)\)", readme)
    assert len(links) >= 20
    assert [link for link in links if not link.startswith("http") and not (ROOT / link).exists()] == []
    assert "pip install . && wavelander reproduce" in readme and "pip install '.[test]' && pytest" in readme


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.slow
@pytest.mark.skipif(CHROMIUM is None, reason="needs Debian's chromium (apt-get install chromium)")
def test_the_quickstart_page_renders_in_headless_chromium(tmp_path: Path) -> None:
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site)], cwd=ROOT, check=True)
    page = (site / "getting-started" / "quickstart" / "index.html").as_uri()
    flags = [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--window-size=1280,2400"]
    shot = tmp_path / "quickstart.png"
    subprocess.run([*flags, f"--screenshot={shot}", page], check=True, capture_output=True, timeout=120)
    dom = subprocess.run([*flags, "--dump-dom", page], check=True, capture_output=True, text=True, timeout=120)
    assert "<title>Quickstart - wavelander</title>" in dom.stdout
    assert 'class="md-nav' in dom.stdout and "Walkthroughs" in dom.stdout
    assert re.search(r"<img[^>]+theta_td_cdf\.png", dom.stdout)
    from PIL import Image

    image = Image.open(shot).convert("L")
    assert image.size == (1280, 2400)
    low, high = image.getextrema()
    assert high - low > 100, "the screenshot is blank"
