"""The project's written pages, for the tests that hold their figures to the commands.

The README and the documentation site's pages (docs/**/*.md) are read as one text, so a
test finds a section by its heading wherever it lives.
"""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [README] + sorted((ROOT / "docs").rglob("*.md"))


def text() -> str:
    """Every page's text, the README first."""
    return "\n".join(p.read_text(encoding="utf-8") for p in PAGES)


def section(title: str) -> list:
    """The lines of the section headed ``title`` (a heading's whole line), to the next heading."""
    lines = text().splitlines()
    start = lines.index(title)
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("#")),
               len(lines))
    return lines[start + 1:end]


def table_rows(lines) -> list:
    """The cells of every markdown table row among ``lines``, each table's header row and
    rule left out (``\\|`` inside a cell is not a separator)."""
    rows, header = [], True
    for line in lines:
        if not line.startswith("|"):
            header = True                          # the next table starts with its header
        elif line.startswith("|-"):
            header = False
        elif not header:
            rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]])
    return rows


def same(shown: str, value) -> bool:
    """Whether ``value``, rounded to the significant digits of ``shown`` (``0.0295``,
    ``65,963``, ``10.0``), is what ``shown`` says."""
    plain = shown.replace(",", "").strip()
    x = float(plain)
    if x == 0:
        return abs(value) < 0.5
    digits = len(re.sub(r"^0+", "", plain.replace(".", "").replace("-", "")).rstrip()) \
        if "." in plain else len(plain.lstrip("-"))
    return float(f"{value:.{digits}g}") == x


def pairs(shown: str, values) -> bool:
    """:func:`same` for each figure of ``shown`` (``0.0295, 0.0464``; ``65,963, 1,000``)
    against ``values`` in order."""
    parts = [p.strip() for p in shown.split(",")]
    if len(parts) == 2 * len(values):             # thousands separators: "65,963, 1,000"
        parts = [",".join(parts[i:i + 2]) for i in range(0, len(parts), 2)]
    return len(parts) == len(values) and all(same(p, v) for p, v in zip(parts, values))
