"""The package map of the developer notes, generated from the code: every module with the
first sentence of its docstring, so that the map cannot drift.

``python -m wrinkle.layout`` prints it; ``wrinkle docs`` writes it into the block
``<!-- layout -->`` of ``docs/developer-notes.md`` (:mod:`wrinkle.docgen`), and
``wrinkle docs --check`` fails when it is stale.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


def first_line(path: Path) -> str:
    """The first sentence of a module's docstring ('' without one): its first paragraph up
    to the first full stop."""
    doc = ast.get_docstring(ast.parse(path.read_text())) or ""
    para = " ".join(doc.strip().split("\n\n")[0].split())
    m = re.search(r"\.\s+(?=[A-Z])", para)  # not "Sec. 2.2"
    return para if m is None else para[: m.start() + 1]


def package_map(root: Path = PACKAGE) -> str:
    """Markdown list: packages (folders) and their modules, in path order."""
    lines = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root.parent)
        if path.name == "__main__.py" or "__pycache__" in path.parts:
            continue
        name = str(rel.with_suffix("")).replace("/", ".")
        if path.name == "__init__.py":
            name = name[: -len(".__init__")]
        depth = len(rel.parts) - (2 if path.name == "__init__.py" else 1)
        lines.append(f"{'  ' * depth}- `{name}`: {first_line(path)}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(package_map())
