"""Inputs of the model that are not states, and the open-loop actuator override."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from .errors import InputError, as_number
from .text import range_text, suggest

LOX_VALVE_MODES = ("given", "average")
#: the actuators an open-loop run may set (``Inputs.actuators``): the loop each one opens
ACTUATORS = {"g_r": "speed PI (fuel rack)", "x_OCV": "O2 PID (O2 control valve opening)",
             "V_c": "compressor P loop (motor voltage [V])", "x_VI": "vent P loop (valve opening)",
             "vlox": "LOX valve (duty or state)"}


#: the controller states each actuator's override holds still (the open loop's frozen states)
FROZEN_STATES = {"g_r": ("z_n",), "x_OCV": ("z_ox", "z_f"), "V_c": (), "x_VI": (), "vlox": ()}


def actuator_range(model, name: str) -> tuple[float, float]:
    """Allowed range of actuator `name` (the motor voltage up to its supply V_max [V])."""
    return (0.0, model.p.motor.V_max) if name == "V_c" else (0.0, 1.0)


def check_actuators(model, actuators: Mapping[str, float]) -> dict:
    """The actuator override checked: known names, finite values in range.

    Raises
    ------
    InputError
        Unknown actuator or value out of range (one line naming it).
    """
    out = {}
    for k, v in actuators.items():
        if k not in ACTUATORS:
            raise InputError(f"unknown actuator {k!r}{suggest(k, ACTUATORS)}; allowed "
                             f"{', '.join(ACTUATORS)}")
        lo, hi = actuator_range(model, k)
        v = as_number(f"actuator {k}", v)
        if not lo <= v <= hi:
            raise InputError(f"actuator {k} = {v:g} is out of range; allowed {range_text(lo, hi)}")
        out[k] = v
    return out


@dataclass(frozen=True)
class Inputs:
    """Inputs of the model that are not states.

    Attributes
    ----------
    n_set : float
        Engine speed set point [rpm].
    C_r : float
        Load torque [N m].
    T_e : float
        Cooling (sea) water temperature [K].
    g_sox_set : float
        Set point of the O2 mass fraction at the engine inlet [-].
    p_c_set : float
        Set point of the closed-loop (separator) pressure [Pa].
    p_so_set : float
        Set point (band centre) of the LOX vessel pressure [Pa].
    y_iox_set : float
        O2 mole fraction of the vent-loop set point law [-] (used when `f_set` is None).
    x0_VI : float
        Bias of the vent P loop [-] (used when `f_set` is None).
    vlox : float
        LOX valve: 1 open, 0 shut (dynamic); the duty cycle in [0, 1] at steady state.
    f_set : float or None
        Compressor mass flow coefficient [-] the vent loop is scheduled for; None
        for the constant set point and bias (see the module docstring).
    lox_valve : str
        ``"given"`` (use `vlox`) or ``"average"`` (duty cycle from the
        equivalent control, see the module docstring).
    dn_set_dt : float
        Rate of change of the speed set point [rpm/s] (ramps).
    dT_e_dt : float
        Rate of change of the sea-water temperature [K/s] (ramps).
    actuators : Mapping[str, float] or None
        Open loop: ``{actuator: value}`` for some of :data:`ACTUATORS`; each
        given value replaces its loop's controller output, and that loop's
        controller states are frozen (zero derivative).  None changes nothing.
    """

    n_set: float
    C_r: float
    T_e: float
    g_sox_set: float
    p_c_set: float
    p_so_set: float
    y_iox_set: float
    x0_VI: float
    vlox: float
    f_set: float | None = None
    lox_valve: str = "given"
    dn_set_dt: float = 0.0
    dT_e_dt: float = 0.0
    actuators: Mapping[str, float] | None = None


