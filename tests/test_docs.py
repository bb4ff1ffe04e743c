"""The documentation: a short README, and a site that builds strictly from the pages.

``mkdocs build --strict`` fails on a broken link, a missing page or anchor, and a
docstring mkdocstrings cannot render; the test builds the site, then builds it once
more with a page that links to a page that does not exist, which must fail.
"""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
MKDOCS = shutil.which("mkdocs")
needs_mkdocs = pytest.mark.skipif(MKDOCS is None, reason="needs mkdocs (pip install "
                                                        "'smc68k[docs]')")


def test_the_readme_is_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 200


def _build(config: Path, site: Path):
    return subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f",
                           str(config), "-d", str(site)], capture_output=True, text=True,
                          timeout=600, env={"NO_MKDOCS_2_WARNING": "1", "PATH": "/usr/bin:/bin"})


def _config_for(docs: Path, where: Path) -> Path:
    """mkdocs.yml with its paths made absolute and its pages taken from ``docs``."""
    cfg = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    cfg["docs_dir"] = str(docs)
    cfg["hooks"] = [str(ROOT / h) for h in cfg["hooks"]]
    handler = cfg["plugins"][1]["mkdocstrings"]["handlers"]["python"]
    handler["paths"] = [str(ROOT / p) for p in handler["paths"]]
    path = where / "mkdocs.yml"
    path.write_text(yaml.safe_dump(cfg))
    return path


@needs_mkdocs
def test_the_site_builds_strictly(tmp_path):
    # from a clean clone's state: the hooks lay out the package's link tree themselves
    shutil.rmtree(ROOT / "build" / "docs-package", ignore_errors=True)
    done = _build(ROOT / "mkdocs.yml", tmp_path / "site")
    assert done.returncode == 0, done.stderr[-3000:]
    api = (tmp_path / "site" / "reference" / "api" / "index.html").read_text()
    assert "static_ranges" in api and "prove_ranges" in api
    cli = (tmp_path / "site" / "reference" / "cli" / "index.html").read_text()
    assert "smc68k scale" in cli and "--tolerance" in cli


@needs_mkdocs
def test_a_broken_link_fails_the_build(tmp_path):
    docs = tmp_path / "docs"
    shutil.copytree(ROOT / "docs", docs)
    with open(docs / "tour.md", "a") as f:
        f.write("\nSee [the missing page](no-such-page.md).\n")
    done = _build(_config_for(docs, tmp_path), tmp_path / "site")
    assert done.returncode != 0
    assert "no-such-page.md" in done.stderr
