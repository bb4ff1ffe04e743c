"""The project's written pages, for the tests that hold their figures to the commands.

The README and the documentation site's pages (docs/**/*.md) are read as one text, so a
test finds a section by its heading wherever it lives.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [README] + sorted((ROOT / "docs").rglob("*.md"))


def text() -> str:
    """Every page's text, the README first."""
    return "\n".join(p.read_text(encoding="utf-8") for p in PAGES)
