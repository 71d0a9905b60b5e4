"""How the benchmark scripts print a table: aligned columns, or Markdown for the docs."""

from __future__ import annotations


def print_table(title: str, header: list[str], rows: list[list[str]], markdown: bool) -> None:
    """Print ``rows`` under ``header`` after a ``title`` line, as Markdown when asked."""
    print(f"\n{title}")
    if markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for r in rows:
            print("| " + " | ".join(r) + " |")
        return
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows, strict=True)]
    for r in [header, *rows]:
        print("  ".join(str(x).ljust(w) for x, w in zip(r, widths, strict=True)))
