"""What every figure of the package shares: the formats and the resolution of the files, the
axis labels (meaning, symbol, unit; chemical formulas with subscripts) and a figure's bytes
(:mod:`cryothermal.studies.figures` and :mod:`cryothermal.studies.run_plots` draw with them)."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..io import figure_png
from ..nomenclature import SYMBOLS
from .defaults import FIGURE_DPI, FIGURE_FORMATS

#: the figures' formats and the default resolution of raster files [dots per inch]
FORMATS, DPI = FIGURE_FORMATS, FIGURE_DPI


def _chem(text: str) -> str:
    """Subscript digits of the chemical formulas of the plant (CO2, O2, H2O)."""
    for a, b in (("CO2", "CO₂"), ("H2O", "H₂O"), ("O2", "O₂")):
        text = text.replace(a, b)
    return text


def axis_label(symbol: str, unit: str | None = None) -> str:
    """Axis label with meaning, symbol and display unit: ``CO₂ vessel total pressure p_sc [bar]``.

    Parameters
    ----------
    symbol : str
        Symbol of :data:`cryothermal.nomenclature.SYMBOLS` (else shown as given).
    unit : str, optional
        Display unit to show instead of the symbol's.

    Returns
    -------
    str
        The label; a dimensionless ratio shows ``[–]``.
    """
    from ..result_views import pretty_unit
    s = SYMBOLS.get(symbol)
    if s is None:
        return f"{symbol} [{pretty_unit(unit)}]" if unit else symbol
    return f"{_chem(label_words(s.meaning))} {symbol} [{pretty_unit(unit or s.display)}]"


#: words after which a symbol belongs to the sentence ("at T_ws")
_LINKS = {"at", "to", "of", "by", "from", "and", "in", "on", "over", "less", "than", "with"}


def _is_symbol(word: str) -> bool:
    return word in SYMBOLS or "_" in word


def label_words(meaning: str) -> str:
    """The words of a symbol's meaning an axis label shows: without the asides in parentheses
    and without a definition by symbols (``"compressor mass flow coefficient m_de / m_de_min
    (eq. 1)"`` -> ``"compressor mass flow coefficient"``)."""
    import re
    text = re.sub(r"\s*\([^()]*\)", "", meaning).strip()
    ratio = re.match(r"^(.*?)\s+(\S+)\s*/\s*(\S+)$", text)
    if ratio and _is_symbol(ratio.group(2)) and _is_symbol(ratio.group(3)):
        return ratio.group(1)
    words = text.split(" / ")[0].split()
    # "... delivery m_de": the label's own symbol follows; "... to p_c at T_ws" keeps its symbols
    while len(words) > 2 and _is_symbol(words[-1]) and words[-2] not in _LINKS:
        words.pop()
    return " ".join(words)


def figure_bytes(fig: Figure, fmt: str = "png", dpi: int = DPI) -> bytes:
    """`fig` rendered to `fmt` (png, svg or pdf) at `dpi` (raster parts)."""
    import io as _io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    if fmt not in FORMATS:
        raise ValueError(f"figure format {fmt!r}; allowed: {', '.join(FORMATS)}")
    if fmt == "png":
        return figure_png(fig, dpi)
    FigureCanvasAgg(fig)
    buf = _io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi, metadata={"Creator": "cryothermal"} if fmt == "pdf" else None)
    return buf.getvalue()
