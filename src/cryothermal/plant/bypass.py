"""Blocks 4-6 - the closed-loop by-pass node and the recirculation pipe WS -> OMM.

Node (gas and O2 mass): ``m_e1 = m_r + m_de``; both branches carry the
dehydrated gas of the separator, O2 mass fraction ``g_deox`` (paper, eq. 2.3
and nomenclature).  Pipe (momentum, quasi-steady, storage neglected as in the
paper): ``p_c - p_b = K m_r |m_r| / (2 rho A^2)``, ``A = pi D^2 / 4``.

The compiled twin of :func:`pipe_flow`, for compiled plant code, is
:func:`cryothermal.plant.separator_kernel.pipe_flow` (the same operations); a
call from Python costs as much as this function, which stays the one the model calls.
"""

from __future__ import annotations

import math


def pipe_dp(m: float, rho: float, D: float, K: float) -> float:
    """Pressure drop [Pa] of mass flow `m` [kg/s] of density `rho` through the pipe."""
    A = math.pi * D * D / 4.0
    return K * m * abs(m) / (2.0 * rho * A * A)


def pipe_flow(dp: float, rho: float, D: float, K: float) -> float:
    """Mass flow [kg/s] driven by pressure difference `dp` [Pa] (signed)."""
    A = math.pi * D * D / 4.0
    return math.copysign(A * math.sqrt(2.0 * rho * abs(dp) / K), dp)
