"""Linear analysis of the plant: linearisation, modes, loop margins, parameter sensitivities.

Built on python-control (:mod:`control`) for the state-space models, frequency
responses and stability margins.
"""
