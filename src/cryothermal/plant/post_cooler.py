"""Block 7 (part) - post-compression water cooler and de-hydrating filter.

Sea-water cooled: the compressed gas leaves at ``T_1 = T_e + dT_pc`` with a
fixed pressure drop ``dp``; the duty is ``Q_pc = m_de (h_4c - h_1)``.
"""

from __future__ import annotations


def outlet_temperature(T_e: float, dT_pc: float) -> float:
    """Gas temperature leaving the post-cooler, T_1 [K]."""
    return T_e + dT_pc
