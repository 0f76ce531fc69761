"""The package map of the README (its "Layout" section), generated from the code: every
module with the first sentence of its docstring, so that the map cannot drift.

``python -m wrinkle.layout`` prints it; ``python -m wrinkle.layout --write README.md``
replaces the block between ``<!-- layout -->`` and ``<!-- /layout -->``; a test checks that
the README's block is current.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
START, END = "<!-- layout -->", "<!-- /layout -->"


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


def replace_block(text: str, block: str) -> str:
    i, j = text.find(START), text.find(END)
    if i < 0 or j < i:
        raise ValueError(f"no '{START}' ... '{END}' block")
    return text[: i + len(START)] + "\n" + block + text[j:]


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--write":
        readme = Path(sys.argv[2])
        readme.write_text(replace_block(readme.read_text(), package_map()))
    else:
        sys.stdout.write(package_map())
