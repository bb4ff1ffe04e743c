"""One report model, rendered to text, Markdown or JSON.

A :class:`Report` holds the machine-readable ``data`` (what JSON prints) and
the human tables made from it (what text and Markdown print).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field

__all__ = ["FORMATS", "Table", "Report"]

FORMATS = ("text", "json", "markdown")


@dataclass
class Table:
    title: str
    columns: list
    rows: list


@dataclass
class Report:
    title: str
    data: dict
    tables: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    def render(self, fmt: str = "text") -> str:
        if fmt == "json":
            return json.dumps(self.data, indent=None, sort_keys=False, default=_jsonable)
        if fmt == "markdown":
            return self._markdown()
        return self._text()

    def _text(self) -> str:
        out = [self.title, "=" * len(self.title)]
        for t in self.tables:
            cells = [[str(c) for c in t.columns]] + [[_fmt(c) for c in r] for r in t.rows]
            widths = [max(len(row[i]) for row in cells) for i in range(len(t.columns))]
            text_col = [i == 0 or any(isinstance(r[i], str) for r in t.rows)
                        for i in range(len(t.columns))]
            out += ["", t.title]
            for k, row in enumerate(cells):
                out.append("  ".join(c.ljust(w) if text_col[i] else c.rjust(w)
                                     for i, (c, w) in enumerate(zip(row, widths))).rstrip())
                if k == 0:
                    out.append("  ".join("-" * w for w in widths))
        out += [""] + self.notes if self.notes else []
        return "\n".join(out)

    def _markdown(self) -> str:
        out = [f"## {self.title}"]
        for t in self.tables:
            out += ["", f"**{t.title}**", "", "| " + " | ".join(map(str, t.columns)) + " |",
                    "|" + "|".join("---" for _ in t.columns) + "|"]
            out += ["| " + " | ".join(_fmt(c) for c in r) + " |" for r in t.rows]
        if self.notes:
            out += [""] + self.notes
        return "\n".join(out)


def _fmt(x) -> str:
    if isinstance(x, float):
        if x != x:
            return "nan"
        if x == 0:
            return "0"
        if abs(x) >= 1e5:
            return f"{x:,.0f}"
        if abs(x) < 1e-3:
            return f"{x:.3e}"
        return f"{x:.4g}" if abs(x) < 100 else f"{x:,.1f}"
    if isinstance(x, int) and not isinstance(x, bool):
        return f"{x:,}"
    return str(x)


def _jsonable(x):
    try:
        return x.item()
    except AttributeError:
        return str(x)
