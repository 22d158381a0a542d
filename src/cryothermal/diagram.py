"""The plant diagram: the paper's Fig. 1 redrawn from the model's own lists.

What is drawn comes from the package, not from a picture kept by hand:

* the blocks are the modules of :mod:`cryothermal.plant` with the names its
  table gives them (:func:`plant_blocks`);
* the states written in each block are :data:`cryothermal.states.STATE_TABLE`;
* the five control loops are the rows of the table of
  :mod:`cryothermal.plant.controllers` (:func:`control_loops`);
* the streams are labelled with the symbols of :data:`cryothermal.nomenclature.SYMBOLS`.

Only where each item sits on the page is kept here (:data:`PLACES`, :data:`STATE_BLOCK`,
:data:`LOOP_ENDS`, :data:`STREAMS`).  A block, a state or a loop the model gains without a
place here makes :func:`plant_figure` raise, naming it, so the diagram cannot silently miss
a part of the plant (the test suite draws it).

``python -m cryothermal.diagram plant.svg`` writes the SVG (text kept as text, so the
names can be searched and read by a screen reader).
"""

from __future__ import annotations

import pkgutil
import re
import sys
from dataclasses import dataclass
from pathlib import Path

#: blocks of :mod:`cryothermal.plant` that are parts of another block, drawn inside it
PARTS = {"osh_wall": "osh"}


@dataclass(frozen=True)
class Loop:
    """One control loop, a row of the table of :mod:`cryothermal.plant.controllers`."""

    controlled: str  # the controlled variable and where it is measured, e.g. "g_sox (OMM)"
    law: str  # PID, PI, P or on/off
    actuator: str  # what it moves, e.g. "OCV opening"

    @property
    def variable(self) -> str:
        """The controlled symbol (``"g_sox"``)."""
        return self.controlled.split()[0]


def _table_rows(doc: str) -> list[list[str]]:
    """Rows of the first reStructuredText simple table in `doc`, cells split on its columns."""
    lines = doc.splitlines()
    rules = [i for i, t in enumerate(lines) if re.fullmatch(r"\s*=+( +=+)*\s*", t)]
    if len(rules) < 3:
        raise ValueError("no simple table in the docstring")
    rule = lines[rules[0]]
    cols = [(m.start(), m.end()) for m in re.finditer(r"=+", rule)]
    rows = []
    for t in lines[rules[1] + 1:rules[2]]:
        if not t.strip():
            continue
        cells = [t[a:(cols[k + 1][0] if k + 1 < len(cols) else None)].strip()
                 for k, (a, _) in enumerate(cols)]
        if cells[0]:
            rows.append(cells)
        else:  # a continuation line of the row above
            rows[-1] = [(c + " " + d).strip() for c, d in zip(rows[-1], cells)]
    return rows


def plant_blocks() -> dict[str, str]:
    """The plant's blocks: module name of :mod:`cryothermal.plant` to its name in Fig. 1.

    The modules are found in the package (compiled ``*_kernel`` modules are the same blocks
    and are left out); the names are those of the package's table.  A module missing from
    the table gets its module name.
    """
    from . import plant

    named = {m.strip("`"): name for m, name in _table_rows(plant.__doc__)[:]}
    modules = sorted(m.name for m in pkgutil.iter_modules(plant.__path__)
                     if not m.name.endswith("_kernel") and not m.name.startswith("_"))
    return {m: named.get(m, m.replace("_", " ")) for m in sorted(set(modules) | set(named))}


def control_loops() -> tuple[Loop, ...]:
    """The five control loops, from the table of :mod:`cryothermal.plant.controllers`."""
    from .plant import controllers

    return tuple(Loop(r[0], r[1], r[2]) for r in _table_rows(controllers.__doc__))


# ---- where things sit (the only hand-kept part) ------------------------------------------------
#: block -> [(label, x, y, width, height)] in page units; a block may be drawn as several boxes
#: (the valves are three devices on three lines)
PLACES: dict[str, list[tuple[str, float, float, float, float]]] = {
    "omm": [("OMM + ROCM", 1.3, 6.3, 2.4, 1.0)],
    "engine": [("Diesel engine", 1.3, 3.8, 2.4, 1.0)],
    "separator": [("WC / WS", 1.3, 1.2, 2.4, 1.0)],
    "bypass": [("by-pass node", 5.0, 1.2, 2.2, 0.8)],
    "compressor": [("LLC", 8.6, 1.2, 2.0, 1.0)],
    "motor": [("M", 8.6, -0.6, 1.4, 0.8)],
    "post_cooler": [("post-cooler", 12.0, 1.2, 2.2, 0.8)],
    "osh": [("OSH", 12.0, 4.6, 2.2, 1.1)],
    "co2_vessel": [("CO2 vessel SC", 16.0, 3.4, 2.6, 1.4)],
    "evaporator": [("LOX evaporator", 16.0, 5.1, 2.6, 0.8)],
    "lox_vessel": [("LOX vessel SO", 16.0, 6.8, 2.6, 1.0)],
    "valves": [("OCV", 7.0, 6.9, 1.2, 0.6), ("VI", 8.4, 3.3, 1.2, 0.6),
               ("VLOX", 18.8, 5.1, 1.2, 0.6)],
    "heat_leaks": [("heat leaks", 19.6, 3.0, 1.6, 0.8)],
    "controllers": [("controllers R1-R3", 13.4, 0.1, 1.0, 0.4)],
}

#: state -> block whose box lists it
STATE_BLOCK = {"n": "engine", "p_b": "omm", "T_b": "omm", "g_sox": "omm", "p_c": "separator",
               "n_c": "compressor", "T_sc": "co2_vessel", "p_sc": "co2_vessel",
               "p_so": "lox_vessel", "z_ox": "controllers", "z_f": "controllers",
               "z_n": "controllers"}

#: controlled variable -> (box measured at, box of the actuator, curvature of the dashed line)
LOOP_ENDS = {"g_sox": ("OMM + ROCM", "OCV", 0.25), "p_c": ("WC / WS", "M", 0.25),
             "p_sc": ("CO2 vessel SC", "VI", -0.2), "p_so": ("LOX vessel SO", "VLOX", 0.25),
             "n": ("Diesel engine", "Diesel engine", 0.0)}

#: streams: (from box, to box, symbol of the flow, what flows, curvature of the arrow)
STREAMS: tuple[tuple[str, str, str, str, float], ...] = (
    ("OMM + ROCM", "Diesel engine", "m_s", "O2/CO2 charge", 0.0),
    ("Diesel engine", "WC / WS", "m_e", "exhaust", 0.0),
    ("WC / WS", "by-pass node", "m_e1", "cool dry gas", 0.0),
    ("by-pass node", "OMM + ROCM", "m_r", "recirculation", 0.0),
    ("by-pass node", "LLC", "m_de", "to liquefaction", 0.0),
    ("LLC", "post-cooler", "m_de", "compressed gas", 0.0),
    ("post-cooler", "OSH", "", "", 0.0),
    ("OSH", "CO2 vessel SC", "m_de", "gas + liquid CO2", 0.0),
    ("CO2 vessel SC", "VI", "m_i", "vent gas", 0.0),
    ("VI", "OMM + ROCM", "m_i", "", 0.0),
    ("LOX vessel SO", "OSH", "m_ox", "O2 vapour", 0.0),
    ("OSH", "OCV", "m_ox", "warm O2", 0.0),
    ("OCV", "OMM + ROCM", "m_ox", "", 0.0),
    ("LOX vessel SO", "VLOX", "", "LOX", -0.3),
    ("VLOX", "LOX evaporator", "", "", 0.0),
    ("LOX evaporator", "LOX vessel SO", "m_ox_evap", "", 0.0),
    ("heat leaks", "CO2 vessel SC", "Q_cd_s", "", 0.0),
    ("heat leaks", "LOX vessel SO", "Q_ox_s", "", 0.0),
    ("M", "LLC", "C_mc", "shaft", 0.0),
)
#: streams leaving the plant: (from box, dx, dy, symbol, what)
OUTLETS = (("WC / WS", -1.3, 0.0, "m_H2O", "water drained"),
           ("CO2 vessel SC", 0.0, -1.4, "m_lcd", "liquid CO2 stored"))

COLOURS = {"gas": "#1f4e79", "O2": "#2e7d32", "CO2": "#6a1b9a", "heat": "#b71c1c",
           "loop": "#e65100", "box": "#eef3f8", "vessel": "#e8f0e8"}


def _missing(blocks: dict[str, str], states, loops) -> list[str]:
    """What the model has and the layout does not place."""
    miss = [f"block '{b}'" for b in blocks if b not in PLACES and b not in PARTS]
    miss += [f"state '{s}'" for s in states if s not in STATE_BLOCK]
    miss += [f"control loop of '{lp.variable}'" for lp in loops if lp.variable not in LOOP_ENDS]
    return miss


def plant_figure():
    """The plant diagram as a matplotlib Figure (the paper's Fig. 1 redrawn).

    Returns
    -------
    matplotlib.figure.Figure
        Blocks with their states, streams labelled with their symbols, the five control
        loops dashed from what they measure to what they move.

    Raises
    ------
    ValueError
        A block, state or control loop of the model that has no place in the layout.
    """
    from matplotlib.figure import Figure

    from .states import STATE_TABLE

    blocks, loops = plant_blocks(), control_loops()
    states = [s.name for s in STATE_TABLE]
    _check_layout(blocks, states, loops)

    fig = Figure(figsize=(13.0, 5.6))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_xlim(-2.4, 20.6)
    ax.set_ylim(-1.7, 8.1)
    ax.set_axis_off()
    boxes = _draw_blocks(ax, blocks, states)
    _draw_streams(ax, boxes)
    _draw_loops(ax, boxes, loops, states)
    ax.text(-2.2, 7.85, "Cryo-thermal closed-cycle Diesel plant (Brighenti, Cantore, Osti, Fig. 1, "
            "redrawn from the model's block list)", fontsize=11, weight="bold", va="center")
    ax.text(-2.2, 7.45, "solid: streams (blue gas loop, green O2, red heat and shaft); "
            "dashed: the five control loops", fontsize=8, color="#444444", va="center")
    return fig


def _check_layout(blocks: dict, states: list[str], loops) -> None:
    """Every block, state and loop has a place in the layout; every stream label is a symbol."""
    from .nomenclature import SYMBOLS

    miss = _missing(blocks, states, loops)
    if miss:
        raise ValueError("the plant diagram has no place for " + ", ".join(miss)
                         + " (add it to cryothermal.diagram.PLACES / STATE_BLOCK / LOOP_ENDS)")
    for s in STREAMS:
        for sym in s[2:3]:
            if sym and sym not in SYMBOLS:
                raise ValueError(f"the plant diagram labels a stream with '{sym}', not a symbol "
                                 f"of cryothermal.nomenclature")


def _draw_blocks(ax, blocks: dict, states: list[str]) -> dict[str, tuple[float, float, float, float]]:
    """The blocks as rounded boxes with their states and parts: ``{label: (x, y, w, h)}``."""
    from matplotlib.patches import FancyBboxPatch

    boxes: dict[str, tuple[float, float, float, float]] = {}
    parts_of = {}
    for part, whole in PARTS.items():
        if part in blocks:
            parts_of.setdefault(whole, []).append(blocks[part])
    for block, places in PLACES.items():
        if block not in blocks:
            continue  # a place kept for a block the package no longer has
        st = [s for s in states if STATE_BLOCK[s] == block]
        for k, (label, x, y, w, h) in enumerate(places):
            boxes[label] = (x, y, w, h)
            if block == "controllers":
                continue  # drawn as the legend of the loops below
            fill = COLOURS["vessel"] if "vessel" in block else COLOURS["box"]
            ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.04",
                                        fc=fill, ec="#333333", lw=1.2, gid=f"block-{block}"))
            lines = [label]
            if k == 0:
                lines.append(f"({block})")
                if st:
                    lines.append("states: " + ", ".join(st))
                lines += [f"+ {p}" for p in parts_of.get(block, [])]
            ax.text(x, y + (0.12 if len(lines) > 2 else 0.08), lines[0], ha="center",
                    va="center", fontsize=9.5, weight="bold")
            if len(lines) > 1:
                ax.text(x, y - 0.18 - 0.06 * (len(lines) - 2), "\n".join(lines[1:]),
                        ha="center", va="center", fontsize=7.2, color="#333333",
                        linespacing=1.15)
    return boxes


def _edge(boxes: dict, a: str, b: str):
    """Points on the outlines of boxes `a` and `b` facing each other."""
    (xa, ya, wa, ha), (xb, yb, wb, hb) = boxes[a], boxes[b]
    dx, dy = xb - xa, yb - ya

    def cut(x, y, w, h, dx, dy):
        if dx == 0 and dy == 0:
            return x, y
        t = min((w / 2 + 0.06) / abs(dx) if dx else 1e9, (h / 2 + 0.06) / abs(dy) if dy else 1e9)
        return x + t * dx, y + t * dy

    return cut(xa, ya, wa, ha, dx, dy), cut(xb, yb, wb, hb, -dx, -dy)


def _kind(sym: str, what: str) -> str:
    """The colour class of a stream: heat, O2, CO2 or gas."""
    if sym.startswith("Q_") or sym == "C_mc":
        return "heat"
    if sym in ("m_ox", "m_ox_evap") or "LOX" in what or "O2" in what:
        return "O2"
    if sym in ("m_lcd",):
        return "CO2"
    return "gas"


def _draw_streams(ax, boxes: dict) -> None:
    """The streams between the blocks and out of the plant, labelled with their symbols."""
    from matplotlib.patches import FancyArrowPatch

    for k, (a, b, sym, what, rad) in enumerate(STREAMS):
        p, q = _edge(boxes, a, b)
        c = COLOURS[_kind(sym, what)]
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=12, lw=1.6, color=c,
                                     connectionstyle=f"arc3,rad={rad}", gid=f"stream-{k}-{sym}"))
        text = " ".join(t for t in (sym, what) if t)
        if text:  # on the arc's midpoint: mid + rad/2 (dy, -dx) for arc3
            mx = (p[0] + q[0]) / 2 + rad / 2 * (q[1] - p[1])
            my = (p[1] + q[1]) / 2 - rad / 2 * (q[0] - p[0])
            horizontal = abs(q[0] - p[0]) > 2.0 * abs(q[1] - p[1])
            ax.text(mx, my + 0.22 if horizontal else my, text, fontsize=7.5, color=c,
                    ha="center" if horizontal else "left", va="center",
                    bbox=dict(fc="white", ec="none", alpha=0.85, pad=0.5))
    for a, dx, dy, sym, what in OUTLETS:
        x, y, w, h = boxes[a]
        p = (x + (-w / 2 - 0.06 if dx < 0 else 0.0), y + (-h / 2 - 0.06 if dy < 0 else 0.0))
        q = (p[0] + dx, p[1] + dy)
        c = COLOURS[_kind(sym, what)]
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=12, lw=1.6, color=c,
                                     gid=f"stream-{sym}"))
        ax.text(q[0] + (0.1 if dx == 0 else 0.0), q[1] + (0.22 if dx else 0.2), f"{sym}\n{what}",
                fontsize=7.5, color=c, ha="left" if dx == 0 else "center", va="center")


def _draw_loops(ax, boxes: dict, loops, states: list[str]) -> None:
    """The five loops, dashed from the measurement to the actuator, and their legend."""
    from matplotlib.patches import FancyArrowPatch

    legend = []
    for k, lp in enumerate(loops):
        sensor, actuator, rad = LOOP_ENDS[lp.variable]
        name = f"L{k + 1}"
        legend.append(f"{name}  {lp.controlled}: {lp.law} -> {lp.actuator}")
        c = COLOURS["loop"]
        if sensor == actuator:  # the speed loop acts on the block it measures: a loop arrow
            x, y, w, h = boxes[sensor]
            p, q = (x - w / 2 - 0.06, y + 0.25), (x - w / 2 - 0.06, y - 0.25)
            ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=10, lw=1.3,
                                         color=c, ls="--", connectionstyle="arc3,rad=1.4",
                                         gid=f"loop-{lp.variable}"))
            ax.text(x - w / 2 - 0.75, y, f"{name}\n{lp.law}", fontsize=7.5, color=c,
                    ha="center", va="center", weight="bold")
            continue
        p, q = _edge(boxes, sensor, actuator)
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=10, lw=1.3, color=c,
                                     ls="--", connectionstyle=f"arc3,rad={rad}",
                                     gid=f"loop-{lp.variable}"))
        ax.text((p[0] + q[0]) / 2 + rad / 2 * (q[1] - p[1]), (p[1] + q[1]) / 2 - rad / 2 * (q[0] - p[0]),
                f"{name} {lp.law}", fontsize=7.5, color=c, weight="bold", ha="center",
                bbox=dict(fc="white", ec="none", alpha=0.85, pad=0.4))
    ctrl_states = ", ".join(s for s in states if STATE_BLOCK[s] == "controllers")
    x, y, _, _ = boxes["controllers R1-R3"]
    ax.text(x, y, "controllers R1-R3 (controllers), states: " + ctrl_states + "\n"
            + "\n".join(legend), fontsize=7.5, color=COLOURS["loop"], ha="left", va="top",
            linespacing=1.35, bbox=dict(fc="white", ec=COLOURS["loop"], lw=0.8, pad=4),
            gid="block-controllers")


def write_svg(path: str | Path) -> Path:
    """Write :func:`plant_figure` as an SVG file (text kept as text) and return its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(svg_text(), encoding="utf-8")
    return path


def svg_text() -> str:
    """:func:`plant_figure` as SVG text (text kept as text, no date: the same plant gives the
    same bytes)."""
    import io

    import matplotlib
    fig = plant_figure()
    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "cryothermal"}):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue()


def inline_svg(title: str = "Plant diagram", text: str | None = None) -> str:
    """The diagram as an ``<svg>`` element to embed in an HTML page: without the XML prolog,
    scaled to the width of its container, named by `title` for screen readers.  `text` is
    :func:`svg_text` if already drawn (drawn here otherwise)."""
    text = svg_text() if text is None else text
    start = text.index("<svg")
    head, body = text[start:].split(">", 1)
    head = re.sub(r'\s(width|height)="[^"]*"', "", head)
    return (f'{head} style="width:100%;height:auto" role="img" aria-label="{title}">'
            f"<title>{title}</title>{body}")


if __name__ == "__main__":  # pragma: no cover - the command line of the module
    print(write_svg(sys.argv[1] if len(sys.argv) > 1 else "plant_diagram.svg"))
