"""Design: from a mission to the lightest (or smallest) plant that flies it at its depth.

::

    import cryothermal.design as cd
    res = cd.optimise("design", depth=6000.0, out_dir="design-6000")
    res.best["M_system"], res.summary(), res.plot()

* :mod:`.variables`: the design variables, bounds and units (a TOML ``[design]`` section);
* :mod:`.constraints`: the named constraints, each a signed margin with its limit;
* :mod:`.evaluate`: a design's quasi-static mission (stationary points of each leg, inventories,
  vessels and masses at the rating depth);
* :mod:`.mass_models`: insulation, exchanger and compressor masses the design adds;
* :mod:`.optimise`: differential evolution (why: its docstring), the Pareto sweep;
* :mod:`.cache`: the evaluations' checkpoint (``resume``);
* :mod:`.verify`: the time-domain re-flight and the sensitivity of the optimum;
* :mod:`.result`, :mod:`.report`: the result object, the HTML report, CSV tables and figures.
"""

from . import optimise as _optimise_module  # noqa: F401  (loaded first: the name below is the function)
from .api import InfeasibleDesign, optimise
from .constraints import CONSTRAINTS, Limits
from .variables import design_space, load_design, variables

__all__ = ["CONSTRAINTS", "InfeasibleDesign", "Limits", "design_space", "load_design", "optimise",
           "variables"]
