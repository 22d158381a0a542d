"""Block 8 - the compressor's variable-speed electric motor.

A permanent-magnet DC motor (armature resistance ``R_a``, torque and back-EMF
constant ``k_t``, no-load current ``I_0`` for friction and iron losses):

* ``I = (V - k_t omega) / R_a``, ``C_mc = k_t (I - I_0)``, ``P_el = V I``.
"""

from __future__ import annotations


def torque(k_t: float, R_a: float, I_0: float, V: float, omega: float) -> tuple[float, float]:
    """Motor shaft torque [N m] and electric power [W] at voltage `V` [V], speed `omega` [rad/s]."""
    current = (V - k_t * omega) / R_a
    return k_t * (current - I_0), V * current


def voltage_for(k_t: float, R_a: float, I_0: float, C: float, omega: float) -> tuple[float, float]:
    """Voltage [V] and electric power [W] that make the motor give torque `C` at `omega`."""
    current = C / k_t + I_0
    V = R_a * current + k_t * omega
    return V, V * current
