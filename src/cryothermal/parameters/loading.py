"""Loading parameter sets: TOML files, the engine map, the shipped sets by name."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:  # pandas is imported where a table is made
    import pandas as pd
from ..io import read_toml
from ..text import suggest
from .checks import _build_section, _check_range
from .maps import heat_rejection, load_compressor_map
from .paramset import Parameters
from .sections import _SECTION_TYPES, DESIGN_CASE, EFFICIENCY, FRACTION, HERE, POS, EngineMap


def _read_toml(path: Path) -> dict:
    return read_toml(path, "parameter file")


def load_engine_map(path: Path) -> EngineMap:
    """Read an engine map file (layout of ``engine_map.toml``)."""
    d = _read_toml(path)
    src = str(path)
    try:
        air, geo, cc = d["air"], d["geometry"], d["closed_cycle"]
        n = np.asarray(air["n"], float)
        C = np.asarray(air["C_max"], float)
        load = np.asarray(air["load"], float)
        rows = air["bsfc"]
        if not isinstance(rows, list) or len(rows) != len(n) or any(
                not isinstance(r, list) or len(r) != len(load) for r in rows):
            raise InputError(f"{src}: [air] bsfc must be {len(n)} rows of {len(load)} values "
                             f"(one row per speed, one value per load)")
        bsfc = np.asarray(rows, float) / 3.6e9  # g/kWh -> kg/J
        eta_v = np.asarray(air["eta_v"], float)
        V_d, derate, x_cool = float(geo["V_d"]), float(cc["derate"]), float(cc["x_cool"])
    except KeyError as exc:
        raise InputError(f"{src}: engine map lacks key {exc}") from None
    except (TypeError, ValueError, OverflowError) as exc:
        raise InputError(f"{src}: engine map has a non-numeric entry ({exc})") from None
    for name, arr in (("[air] n", n), ("[air] C_max", C), ("[air] load", load), ("[air] bsfc", bsfc),
                      ("[air] eta_v", eta_v), ("[geometry] V_d", V_d), ("[closed_cycle] derate", derate),
                      ("[closed_cycle] x_cool", x_cool)):
        if not np.all(np.isfinite(arr)):
            raise InputError(f"{src}: {name} must hold finite numbers, got {np.ravel(arr).tolist()}")
    if n.ndim != 1 or len(n) < 2 or np.any(np.diff(n) <= 0):
        raise InputError(f"{src}: [air] n must be at least 2 increasing speeds")
    for name, arr in (("C_max", C), ("eta_v", eta_v)):
        if arr.shape != n.shape:
            raise InputError(f"{src}: [air] {name} needs {len(n)} values (one per speed)")
    if load.ndim != 1 or np.any(np.diff(load) <= 0) or load[0] <= 0 or load[-1] != 1.0:
        raise InputError(f"{src}: [air] load must increase within (0, 1] and end at 1.0")
    if bsfc.shape != (len(n), len(load)):
        raise InputError(f"{src}: [air] bsfc must be {len(n)} rows of {len(load)} values")
    for name, arr, rng in (("C_max", C, POS), ("bsfc", bsfc, POS), ("eta_v", eta_v, EFFICIENCY)):
        for v in np.ravel(arr):
            _check_range(float(v), rng, f"{src}: [air] {name} entry", "")
    _check_range(V_d, POS, f"{src}: [geometry] V_d", "m3")
    _check_range(derate, EFFICIENCY, f"{src}: [closed_cycle] derate", "")
    _check_range(x_cool, FRACTION, f"{src}: [closed_cycle] x_cool", "")
    cool_load, cool_rel = heat_rejection(d, src)
    return EngineMap(n, C, load, bsfc, eta_v, V_d, derate, x_cool, cool_load, cool_rel, src)


def load_parameters(path: str | Path | None = None) -> Parameters:
    """Load a parameter set; the design case when `path` is None.

    Parameters
    ----------
    path : str or Path, optional
        TOML parameter file.  Its ``[engine] map`` and ``[compressor] map`` are
        read relative to the file, or, when no such file is there, as the
        package's built-in map of that name (``engine_map.toml``,
        ``compressor_map.toml``).

    Raises
    ------
    InputError
        Unknown, missing, mistyped or out-of-range value, naming file, key,
        value and allowed range.
    """
    p = Path(path) if path is not None else DESIGN_CASE
    d = _read_toml(p)
    src = str(p)
    for sec in d:
        if sec not in _SECTION_TYPES:
            hint = suggest(sec, _SECTION_TYPES).replace(" '", " [").replace("'?", "]?")
            raise InputError(f"{src}: unknown section [{sec}]{hint}")
    secs = {}
    for sec, cls in _SECTION_TYPES.items():
        if sec not in d:
            raise InputError(f"{src}: section [{sec}] is missing")
        if not isinstance(d[sec], dict):
            raise InputError(f"{src}: [{sec}] must be a table")
        secs[sec] = _build_section(cls, sec, d[sec], src)
    emap_path = _beside(p, secs["engine"].map)
    if not emap_path.exists() and (HERE / secs["engine"].map).is_file():
        emap_path = HERE / secs["engine"].map  # the built-in map, named by its file name
    emap = load_engine_map(emap_path)
    cmap_path = _beside(p, secs["compressor"].map)
    if not cmap_path.exists() and (HERE / secs["compressor"].map).is_file():
        cmap_path = HERE / secs["compressor"].map  # a built-in map, named by its file name
    cmap = load_compressor_map(cmap_path)
    _check_consistency(secs, src)
    return Parameters(**secs, engine_map=emap, compressor_map=cmap, source=src)


def _beside(p: Path, name: str) -> Path:
    """A data file named in parameter file `p`: absolute, or relative to `p`'s folder."""
    path = Path(name)
    return path if path.is_absolute() else p.parent / path


def _check_consistency(secs: dict, src: str) -> None:
    osh = secs["osh"]
    if not osh.D_i < osh.D_o < osh.D_s:
        raise InputError(f"{src}: [osh] needs D_i < D_o < D_s, got {osh.D_i:g} m, "
                         f"{osh.D_o:g} m, {osh.D_s:g} m")
    cd = secs["co2_vessel"]
    if not cd.M_l < cd.M_max:
        raise InputError(f"{src}: [co2_vessel] needs M_l < M_max (liquid held below the capacity), "
                         f"got M_l = {cd.M_l:g} kg, M_max = {cd.M_max:g} kg")
    env = secs["environment"]
    if env.T_e + secs["post_cooler"].dT_pc >= 330.0:
        raise InputError(f"{src}: [environment] T_e = {env.T_e:g} K leaves no cooling margin")


def design_case() -> Parameters:
    """The paper's design case (Tables 1-2 and our calibrated plant data)."""
    return load_parameters(None)


# ------------------------------------------------------------------------ shipped sets
def _sets() -> dict[str, tuple[str, str, dict, dict]]:
    """The shipped sets: name -> (file, description, changes from the file, their reasons)."""
    from ..studies.defaults import DEFAULT_VARIANT, OUR_VARIANT, OUR_VARIANT_CHANGES, PAPER_VARIANT_CHANGES
    ours = [c for c in OUR_VARIANT_CHANGES if c not in PAPER_VARIANT_CHANGES]

    def listed(changes):
        return ", ".join(c.label() for c in changes)

    def why(changes):
        return {(c.section, c.key): c.why for c in changes}

    return {
        "design_case": (DESIGN_CASE.name, "the paper's design case (Tables 1-2) with our plant data, "
                        "some calibrated (marked so in the file)", {}, {}),
        "paper_variant": (DESIGN_CASE.name, "the paper's suggested variant (R9): the design case with "
                          + listed(PAPER_VARIANT_CHANGES), DEFAULT_VARIANT, why(PAPER_VARIANT_CHANGES)),
        "our_variant": (DESIGN_CASE.name, "our second variant, not the paper's: the paper's variant "
                        "and " + listed(ours), OUR_VARIANT, why(OUR_VARIANT_CHANGES)),
    }


def parameter_sets() -> pd.DataFrame:
    """The parameter sets shipped with the package.

    The paper gives one design case and one suggested variant (its claim R9);
    the second variant is ours (what R9 would take).  No set is calibrated to
    the paper's figures as a whole: the design case's calibrated values say so
    beside them.

    Returns
    -------
    pandas.DataFrame
        Columns ``name, file, description``; :func:`parameter_set` loads one by name.
    """
    import pandas as pd
    rows = [{"name": k, "file": f, "description": d} for k, (f, d, _, _) in _sets().items()]
    return pd.DataFrame(rows, columns=["name", "file", "description"])


def parameter_set(name: str) -> Parameters:
    """A shipped set by name (:func:`parameter_sets`): ``parameter_set("paper_variant")``."""
    sets = _sets()
    if name not in sets:
        raise InputError(f"unknown parameter set '{name}'{suggest(name, sets)}; shipped sets: "
                         f"{', '.join(sets)}")
    file, _, changes, why = sets[name]
    p = load_parameters(HERE / file)
    if not changes:
        return p
    label = name.replace("_", " ").replace("paper", "the paper's")
    changes = {**changes, "case": {**changes.get("case", {}), "name": f"{p.case.name}, {label}"}}
    return p.replace(notes={**why, ("case", "name"): f"{label} of the design case"}, **changes)


def resolve(name_or_path: str | Path | None) -> Parameters:
    """A shipped set by name, or a parameter file by path (the design case if None)."""
    if name_or_path is None:
        return design_case()
    text = str(name_or_path)
    if text in _sets():
        return parameter_set(text)
    if not text.lower().endswith(".toml") and not Path(text).exists():
        raise InputError(f"'{text}' is neither a shipped parameter set ({', '.join(_sets())}) "
                         f"nor a .toml file{suggest(text, _sets())}")
    return load_parameters(text)
