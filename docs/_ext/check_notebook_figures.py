"""Check that every notebook of the documentation shows the figures it draws.

``python docs/_ext/check_notebook_figures.py docs/_build`` reads the notebooks the build
executed (MyST-NB writes them to ``<build>/jupyter_execute``) and fails, naming the notebook
and the cell, when a code cell that draws (``plt.subplots``, ``.plot(``, a ``plot_*(`` or
``*_figure(`` call, ``display(fig``) has no image among its outputs, or when an output shows a
figure's text repr (``<Figure size ...>``) instead of the figure. Run by ``.ci/docs`` after the
build.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

DRAWS = re.compile(r"plt\.subplots|\.plot\(|\bplot_\w+\(|_figure\(|display\(fig")
IMAGES = ("image/png", "image/svg+xml", "image/jpeg")


def problems(executed: Path, sources: Path) -> list[str]:
    """What is wrong with the executed notebooks of `sources` found under `executed`."""
    out = []
    for src in sorted(sources.glob("*.ipynb")):
        done = executed / src.name
        if not done.is_file():
            out.append(f"{src.name}: not executed by the build")
            continue
        cells = [c for c in json.loads(done.read_text())["cells"] if c["cell_type"] == "code"]
        for k, c in enumerate(cells, 1):
            source = "".join(c["source"])
            outputs = c.get("outputs", [])
            kinds = {t for o in outputs for t in o.get("data", {})}
            # a figure's text repr, in an output that has no image of it (an image output
            # carries the repr as its plain-text fallback)
            texts = "".join("".join(o.get("data", {}).get("text/plain", "")) + "".join(o.get("text", ""))
                            for o in outputs if not set(o.get("data", {})) & set(IMAGES))
            if "<Figure size" in texts:
                out.append(f"{src.name}, code cell {k}: shows a figure's repr, not the figure")
            if DRAWS.search(source) and not kinds & set(IMAGES):
                out.append(f"{src.name}, code cell {k}: draws but shows no image")
    return out


def main(argv: list[str]) -> int:
    build = Path(argv[1]) if len(argv) > 1 else Path("docs/_build")
    docs = Path(__file__).resolve().parents[1]
    found = problems(build / "jupyter_execute" / "notebooks", docs / "notebooks")
    for p in found:
        print(f"notebook figures: {p}", file=sys.stderr)
    if not found:
        n = len(list((docs / "notebooks").glob("*.ipynb")))
        print(f"notebook figures: every figure of the {n} notebooks is shown")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
