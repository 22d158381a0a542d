"""Parameter sets: plain data read from TOML files.

A parameter set is one TOML file (``design_case.toml`` is the paper's design
case) whose sections map one-to-one onto the dataclasses of
:mod:`~cryothermal.parameters.sections`, plus an engine map file it names.
Every value carries its source or reasoning as a comment next to it in the
file.  Loading (:mod:`~cryothermal.parameters.loading`) checks every key
(unknown keys get a "did you mean"), every type and every range, and names
file, key, value and allowed range in its error.

The names are defined in the submodules and importable from here:
:mod:`.sections` (the section dataclasses), :mod:`.paramset` (:class:`Parameters`),
:mod:`.checks` (unit parsing and range checks), :mod:`.loading` (reading files,
the shipped sets) and :mod:`.writing` (TOML writing).
"""

from __future__ import annotations

from .checks import (
    UNITS,
    _build_section,
    _check_range,
    _finite_number,
    _parse_quantity,
    _pint_text,
    _quantity_value,
    _range_text,
    _units,
)
from .loading import (
    _beside,
    _check_consistency,
    _read_toml,
    _sets,
    design_case,
    load_engine_map,
    load_parameters,
    parameter_set,
    parameter_sets,
    resolve,
)
from .maps import CompressorMap, heat_rejection, load_compressor_map
from .paramset import REPR_MAX, Parameters
from .sections import *  # the section dataclasses and the range constants (its __all__)
from .sections import _SECTION_TYPES, _f
from .writing import (
    _KEY_LINE,
    _changed_note,
    _changes_from_source,
    _comment_of,
    _key_comments,
    _same,
    _same_map,
    _toml_text,
    _toml_value,
    _unit_text,
    _was,
    _wrapped,
)
