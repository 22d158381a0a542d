"""The table of the model's states: every fact about a state in one row.

State vectors, indices, units, error scales and names all derive from
:data:`STATE_TABLE`; code outside the model's hot loop addresses states by
name (:func:`index`, :func:`vector`, :func:`as_dict`).  Adding a state is one
row here and its derivative in the model's evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class State:
    """One state of the model.

    Attributes
    ----------
    name : str
        Symbol (the paper's where it has one).
    unit : str
        SI unit (speeds in rpm).
    equation : str
        The balance whose derivative it is (the paper's equation number).
    scale : float
        Smallest typical magnitude [unit]: floor of the integrators' error
        weights and Jacobian steps (the state's own size is used above it).
    """

    name: str
    unit: str
    equation: str
    scale: float


#: the 12 states, in the order of the state vector
STATE_TABLE: tuple[State, ...] = (
    State("n", "rpm", "engine shaft (1.1)", 100.0),
    State("p_b", "Pa", "OMM mass (2.1)", 1e4),
    State("T_b", "K", "OMM energy (2.2)", 10.0),
    State("g_sox", "-", "OMM O2 (2.3)", 0.01),
    State("p_c", "Pa", "WS gas mass (3.1)", 1e4),
    State("n_c", "rpm", "compressor shaft (7.1)", 100.0),
    State("T_sc", "K", "cold-system energy (9.1)", 10.0),
    State("p_sc", "Pa", "CO2 vessel O2 (11.1)", 1e4),
    State("p_so", "Pa", "LOX vapour mass (10.1)", 1e4),
    State("z_ox", "-", "O2 PID integral", 0.01),
    State("z_f", "-", "O2 PID filter", 0.01),
    State("z_n", "-", "speed PI integral", 0.01),
)
STATES = tuple(s.name for s in STATE_TABLE)
STATE_UNITS = tuple(s.unit for s in STATE_TABLE)
#: name of the balance behind each state's derivative
EQUATIONS = tuple(s.equation for s in STATE_TABLE)
SCALE_FLOORS = np.array([s.scale for s in STATE_TABLE])
N_STATES = len(STATE_TABLE)
INDEX = {s.name: k for k, s in enumerate(STATE_TABLE)}
#: the balance of each state by the state's name
EQUATION_OF = {s.name: s.equation for s in STATE_TABLE}


def index(name: str) -> int:
    """Position of state `name` in the state vector."""
    try:
        return INDEX[name]
    except KeyError:
        raise KeyError(f"{name!r} is not a state; states are {', '.join(STATES)}") from None


def vector(values: dict) -> np.ndarray:
    """State vector from ``{name: value}`` (every state must be given)."""
    missing = [s for s in STATES if s not in values]
    if missing:
        raise KeyError(f"states missing: {', '.join(missing)}")
    return np.array([float(values[s]) for s in STATES])


def as_dict(x) -> dict[str, float]:
    """``{name: value}`` of a state vector."""
    return {s: float(v) for s, v in zip(STATES, x)}
