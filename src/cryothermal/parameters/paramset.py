"""The complete parameter set, :class:`Parameters`: browse, compare, change and save it."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InputError

if TYPE_CHECKING:  # pandas is imported where a table is made
    import pandas as pd
from .checks import _build_section
from .maps import CompressorMap
from .sections import (
    _SECTION_TYPES,
    HERE,
    OMM,
    OSH,
    Case,
    CO2Vessel,
    Compressor,
    Controllers,
    EngineData,
    EngineMap,
    Environment,
    Evaporator,
    FuelData,
    LOXVessel,
    Mission,
    Motor,
    PostCooler,
    Recirculation,
    Separator,
    Setpoints,
    Valves,
)
from .writing import (
    _changed_note,
    _changes_from_source,
    _key_comments,
    _same,
    _same_map,
    _toml_text,
    _unit_text,
)

#: longest text of ``repr(Parameters)`` [characters]
REPR_MAX = 240


@dataclass(frozen=True)
class Parameters:
    """A complete parameter set."""

    case: Case
    mission: Mission
    environment: Environment
    setpoints: Setpoints
    fuel: FuelData
    engine: EngineData
    omm: OMM
    separator: Separator
    recirculation: Recirculation
    compressor: Compressor
    motor: Motor
    post_cooler: PostCooler
    osh: OSH
    evaporator: Evaporator
    co2_vessel: CO2Vessel
    lox_vessel: LOXVessel
    valves: Valves
    controllers: Controllers
    engine_map: EngineMap
    compressor_map: CompressorMap
    source: str = ""
    #: the source or reasoning of values changed from the file, ``{(block, key): text}``
    #: (a shipped variant's reasons); :meth:`to_frame` and :meth:`to_toml` show it
    notes: dict = field(default_factory=dict, repr=False)

    def replace(self, notes: dict | None = None, **sections: dict[str, Any]) -> Parameters:
        """A copy with some values changed: ``p.replace(case={"f": 1.15})``.

        `notes` may give the source or reasoning of the new values,
        ``{(block, key): text}``; a value changed without one loses the note it had.
        """
        new = {}
        kept = {k: v for k, v in self.notes.items() if k[1] not in sections.get(k[0], {})}
        new["notes"] = {**kept, **(notes or {})}
        for sec, changes in sections.items():
            cur = getattr(self, sec, None)
            if cur is None or sec in ("engine_map", "compressor_map"):
                raise InputError(f"unknown parameter section '{sec}'")
            data = dataclasses.asdict(cur)
            data.update(changes)
            new[sec] = _build_section(type(cur), sec, data, "(replace)")
        return dataclasses.replace(self, **new)

    # ------------------------------------------------------------------ browse, compare, save
    def entries(self) -> list[tuple[str, str, Any, str]]:
        """Every value of the set: ``(block, key, value, SI unit)`` in file order."""
        out = []
        for sec in _SECTION_TYPES:
            obj = getattr(self, sec)
            for f in dataclasses.fields(obj):
                out.append((sec, f.name, getattr(obj, f.name), _unit_text(f.metadata.get("unit", ""))))
        return out

    def to_frame(self) -> pd.DataFrame:
        """The set as a table: ``block, key, value, unit, note`` (SI; the note is the source
        or reasoning written beside the value in the set's file, when there is one)."""
        import pandas as pd
        notes = _key_comments(self.source)
        changed = _changes_from_source(self)
        rows = []
        for b, k, v, u in self.entries():
            u = u or ("" if isinstance(v, str) else "-")
            note = notes.get(b, {}).get(k, "")
            if note.startswith(f"[{u}]"):  # the unit is its own column
                note = note[len(u) + 2:].lstrip()
            if (b, k) in changed:  # the file's note is about the value this one replaced
                note = _changed_note(self, b, k, changed[(b, k)], note)
            rows.append({"block": b, "key": k, "value": v, "unit": u, "note": note})
        return pd.DataFrame(rows, columns=["block", "key", "value", "unit", "note"])

    def diff(self, other: Parameters) -> pd.DataFrame:
        """What differs from `other`: one row per value, SI.

        Parameters
        ----------
        other : Parameters
            The set to compare with.

        Returns
        -------
        pandas.DataFrame
            Columns ``key, block, unit, this, other`` (empty when the sets are equal).
            A differing engine or compressor map is one row, key ``(table)``, with the
            two files' names.
        """
        import pandas as pd
        if not isinstance(other, Parameters):
            raise InputError(f"diff: needs another Parameters, got {type(other).__name__}")
        rows = []
        for (b, k, v, u), (_, _, w, _) in zip(self.entries(), other.entries()):
            if not _same(v, w):
                rows.append({"key": k, "block": b, "unit": u, "this": v, "other": w})
        for b in ("engine_map", "compressor_map"):
            a, c = getattr(self, b), getattr(other, b)
            if not _same_map(a, c):
                rows.append({"key": "(table)", "block": b, "unit": "", "this": Path(a.source).name,
                             "other": Path(c.source).name})
        out = pd.DataFrame(rows, columns=["key", "block", "unit", "this", "other"], dtype=object)
        return out.astype({"key": str, "block": str, "unit": str})

    def __eq__(self, other) -> bool:
        """Equal values in every block and equal map tables (the files' names aside)."""
        if not isinstance(other, Parameters):
            return NotImplemented
        return len(self.diff(other)) == 0

    __hash__ = None  # a set holds arrays (the maps): compared by value, not hashable

    def to_toml(self, path: str | Path, copy_maps: bool = False) -> Path:
        """Write the set as a parameter file that :func:`load_parameters` (and every command's
        ``--params``) reads back to an equal set.

        Each value keeps the source or reasoning written beside it in the set's
        file; a value changed from that file (:meth:`replace`) says so, with the
        value it replaced, and the header lists every change.

        Parameters
        ----------
        path : str or Path
            The TOML file to write (atomically); its folder is created.
        copy_maps : bool
            Copy the engine and compressor map files beside it (a folder that moves as
            one).  Otherwise the maps are named: by file name when they are the
            package's own or already beside `path`, else by absolute path.

        Returns
        -------
        Path
            The file written.
        """
        from ..io import atomic_write_bytes, atomic_write_text
        path = Path(path)
        if path.suffix.lower() != ".toml":
            raise InputError(f"parameter file '{path}' must end in .toml")
        folder = path.parent.resolve()
        maps = {}
        for sec, m in (("engine", self.engine_map), ("compressor", self.compressor_map)):
            src = Path(m.source).resolve() if m.source else None
            if src is None or not src.is_file():
                raise InputError(f"to_toml: the {sec} map's file '{m.source}' is gone; the set "
                                 f"cannot name its table")
            beside = folder / src.name
            if copy_maps and beside != src:
                if beside.exists() and beside.read_bytes() != src.read_bytes():
                    raise InputError(f"to_toml: '{beside}' exists and is another map; not overwritten")
                atomic_write_bytes(beside, src.read_bytes())
            if beside == src or copy_maps:
                maps[sec] = src.name
            elif src == (HERE / src.name).resolve() and not beside.exists():
                maps[sec] = src.name  # the package's own map, found by its name
            else:
                maps[sec] = str(src)
        return atomic_write_text(path, _toml_text(self, maps))

    def __repr__(self) -> str:
        sp, env = self.setpoints, self.environment
        src = Path(self.source).name if self.source else "(no file)"
        n_values = len(self.entries())
        text = (f"<Parameters {self.case.name!r} from {src}: {len(_SECTION_TYPES)} blocks, {n_values} "
                f"values; f = {self.case.f:g}, g_sox = {sp.g_sox:g}, p_c = {sp.p_c / 1e5:g} bar, "
                f"p_so = {sp.p_so / 1e5:g} bar, T_e = {env.T_e - 273.15:g} °C>")
        return text if len(text) <= REPR_MAX else text[:REPR_MAX - 4] + "...>"

    def _repr_html_(self) -> str:
        import html
        df = self.to_frame()
        rows = []
        for block, sub in df.groupby("block", sort=False):
            rows.append(f'<tr><th colspan="4" style="text-align:left">[{html.escape(block)}]</th></tr>')
            for r in sub.itertuples():
                v = r.value
                shown = "unset" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v))
                note = r.note if len(r.note) <= 160 else r.note[:157] + "..."
                rows.append(f"<tr><td><code>{html.escape(r.key)}</code></td>"
                            f"<td style='text-align:right'>{html.escape(shown)}</td>"
                            f"<td>{html.escape(r.unit)}</td><td style='text-align:left'>"
                            f"{html.escape(note)}</td></tr>")
        caption = html.escape(repr(self).strip("<>"))
        return (f"<table><caption style='text-align:left'>{caption}</caption>"
                "<tr><th>key</th><th>value</th><th>unit (SI)</th><th>source or reasoning</th></tr>"
                + "".join(rows) + "</table>")

