"""Scenarios of the time-domain simulation: what a run does, read from TOML.

A scenario file (see the examples in ``cryothermal/experiments/examples``)::

    [scenario]
    name = "torque step at 2400 rpm"
    description = "..."
    duration = 120.0              # [s]
    parameters = "my_case.toml"   # optional, relative to this file (default: the design case)

    [inputs]                      # each a number, or a table (below)
    n_set = 2400.0                # engine speed set point [rpm]
    C_r = { initial = 30.0, steps = [[10.0, 33.0]] }   # load torque [N m]
    T_e = 288.15                  # sea-water temperature [K]
    # g_sox_set [-], p_c_set [Pa], p_so_set [Pa]: set points (default: the parameter file's)

    [overrides.controllers]       # any parameter section: gains, set points, plant data
    Kp_n = 0.012

    [control]
    f = 1.3                       # flow coefficient of the vent loop (default: [case] f)
    vent_law = "scheduled"        # or "fixed" (see cryothermal.model)
    lox_valve = "on_off"          # or "average"
    lox_valve_initial = "open"    # or "shut"

    [solver]
    method = "bdf"                # rk4 | milne | bdf | cvode | lsoda | radau
    rtol = 1e-6                   # adaptive methods
    max_step = 60.0               # [s] adaptive methods
    time_steps = 0.005            # [s] rk4/milne: a step, or [[t_until, step], ...]
    output_interval = 0.5         # [s] between rows of the time series

    [output]
    plots = true

    [limits]                      # physical limits: "stop" (default) or "warn"
    lox_exhausted = "stop"        # [lox_vessel] M_lox0 evaporated
    co2_full = "stop"             # [co2_vessel] M_max of liquid CO2 stored
    co2_freeze = "stop"           # T_sc at the CO2 triple point
    coil_frost = "stop"           # the evaporator coil's outer wall at the CO2 triple point
    compressor_limit = "warn"     # n_c at [compressor] n_c_max
    ocv_saturated = "stop"        # the O2 control valve asked for more than fully open

Input signals, in the ``[inputs]`` table:

* a number: constant;
* ``{ initial = v0, steps = [[t, v], ...], ramps = [[t_start, t_end, v_end], ...] }``:
  steps set the value at ``t``; a ramp goes linearly from the value at ``t_start``
  to ``v_end`` at ``t_end``;
* ``{ table = [[t, v], ...], interpolation = "linear" }`` (or ``"previous"``, held).

Times in seconds from the start.  Loading checks every key (with a "did you
mean"), type and range, and names the file, key, value and allowed range in
its error (:class:`~cryothermal.errors.InputError`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..events import LIMIT_ACTIONS, LIMITS
from ..io import read_toml
from ..parameters import Parameters, load_parameters
from ..plant import engine
from ..solvers.integrators import FIXED_STEP, METHODS
from ..text import suggest
from .entries import _choice, _num, _rows, _signal
from .signals import Signal

EXAMPLES = Path(__file__).parent / "examples"

#: input signals: (unit, meaning, parameter it defaults to)
INPUTS = {
    "n_set": ("rpm", "engine speed set point", None),
    "C_r": ("N m", "load torque", None),
    "T_e": ("K", "sea (cooling) water temperature", ("environment", "T_e")),
    "g_sox_set": ("-", "set point of the O2 mass fraction at the engine inlet", ("setpoints", "g_sox")),
    "p_c_set": ("Pa", "set point of the closed-loop pressure", ("setpoints", "p_c")),
    "p_so_set": ("Pa", "set point of the LOX vessel pressure", ("setpoints", "p_so")),
}
VENT_LAWS = ("scheduled", "fixed")
LOX_VALVES = ("on_off", "average")
SECTIONS = {
    "scenario": ("name", "description", "duration", "parameters"),
    "inputs": tuple(INPUTS),
    "overrides": None,
    "control": ("f", "vent_law", "lox_valve", "lox_valve_initial"),
    "solver": ("method", "rtol", "max_step", "time_steps", "output_interval"),
    "output": ("plots",),
    "limits": LIMITS,
}


@dataclass(frozen=True)
class SolverOptions:
    """How to integrate.

    Attributes
    ----------
    method : str
        ``"rk4"``, ``"milne"`` (fixed steps) or ``"bdf"``, ``"cvode"``, ``"lsoda"``, ``"radau"`` (adaptive).
    rtol : float
        Relative tolerance of the adaptive methods [-].
    max_step : float
        Largest step of the adaptive methods [s].
    time_steps : float or tuple or None
        Steps of rk4/milne [s]: one step, or ``((t_until, step), ...)``.
    output_interval : float or None
        Time between rows of the time series [s]; None: about 500 rows.
    """

    method: str = "bdf"
    rtol: float = 1e-6
    max_step: float = 60.0
    time_steps: Any = None
    output_interval: float | None = None


@dataclass(frozen=True)
class Scenario:
    """A time-domain run: inputs over time, overrides, control options, solver.

    Attributes
    ----------
    name, description : str
        For reports.
    duration : float
        Simulated time [s].
    inputs : dict[str, Signal]
        Input signals by name (:data:`INPUTS`); missing ones are constant at the
        parameter set's value.
    overrides : dict[str, dict]
        Parameter changes, ``{section: {key: value}}``.
    parameters : Path or None
        Parameter file (None: the design case).
    f : float or None
        Flow coefficient the vent loop is set for [-] (None: the parameter set's).
    vent_law : str
        ``"scheduled"`` or ``"fixed"``.
    lox_valve : str
        ``"on_off"`` or ``"average"``.
    lox_valve_initial : str
        ``"open"`` or ``"shut"``.
    solver : SolverOptions
        Integration.
    plots : bool
        Whether ``write`` makes the PNG plots.
    limits : dict[str, str]
        ``"stop"`` or ``"warn"`` for each physical limit (LOX exhausted, CO2 vessel
        full, CO2 at its triple point, compressor at its speed limit); missing
        ones stop the run.
    source : str
        File the scenario came from ("" if built in code).
    """

    name: str
    duration: float
    inputs: dict = field(default_factory=dict)
    description: str = ""
    overrides: dict = field(default_factory=dict)
    parameters: Path | None = None
    f: float | None = None
    vent_law: str = "scheduled"
    lox_valve: str = "on_off"
    lox_valve_initial: str = "open"
    solver: SolverOptions = SolverOptions()
    plots: bool = True
    limits: dict = field(default_factory=dict)
    source: str = ""

    def replace(self, labels: dict | None = None, **changes) -> Scenario:
        """A copy with some fields changed, checked as a scenario file is.

        ``solver`` may be a dict of some of its fields; the solver options and the
        duration are checked by :func:`solver_options`.  `labels` names the entries
        in messages (e.g. ``{"rtol": "--rtol"}``; default ``"[solver] rtol"``).
        """
        if "duration" in changes:
            changes["duration"] = _num(changes["duration"], (labels or {}).get("duration", "duration"),
                                       lo=0.0, lo_open=True, hi=MAX_DURATION, unit="s")
        if "solver" in changes or "duration" in changes:
            so = dataclasses.asdict(self.solver)
            new = changes.get("solver", {})
            so.update(dataclasses.asdict(new) if isinstance(new, SolverOptions) else new)
            names = labels or {}
            changes["solver"] = solver_options(so, changes.get("duration", self.duration),
                                               lambda k: names.get(k, f"[solver] {k}"))
        return dataclasses.replace(self, **changes)

    def late_changes(self) -> list[str]:
        """A sentence for each input whose steps, ramps or table rows come after the end.

        They are accepted (a scenario may be cut short with a shorter duration) but
        not simulated, which the user should be told.
        """
        out = []
        for name, sig in self.inputs.items():
            late = [t for t in sig.breakpoints() if t > self.duration]
            if late:
                shown = ", ".join(f"{t:g}" for t in late[:4]) + (", ..." if len(late) > 4 else "")
                out.append(f"[inputs] {name} changes at t = {shown} s, after the end of the run "
                           f"(duration {self.duration:g} s): not simulated")
        return out

    def load_params(self) -> Parameters:
        """The parameter set with the scenario's overrides."""
        params = load_parameters(self.parameters)
        if self.overrides:
            try:
                params = params.replace(**self.overrides)
            except InputError as exc:
                where = self.source or "scenario"
                raise InputError(f"{where}: [overrides] {str(exc).replace('(replace): ', '')}") from None
        return params

    def signal(self, name: str, params: Parameters) -> Signal:
        """The input `name` over time (constant at the parameter value if not given)."""
        if name in self.inputs:
            return self.inputs[name]
        default = INPUTS[name][2]
        if default is None:
            raise InputError(f"{self.source or 'scenario'}: [inputs] {name} is missing")
        return Signal.constant(getattr(getattr(params, default[0]), default[1]))

    def breakpoints(self) -> list[float]:
        """Times [s] where some input jumps or changes slope."""
        return sorted({t for s in self.inputs.values() for t in s.breakpoints()})

    def validate(self, params: Parameters | None = None) -> Parameters:
        """Check the inputs against the parameter set; returns it (with overrides)."""
        params = params or self.load_params()
        where = self.source or "scenario"
        lo, hi = engine.speed_range(params.engine_map)
        fields = dataclasses.fields(type(params.environment))
        T_rng = next(f.metadata["range"] for f in fields if f.name == "T_e")
        sp_fields = {f.name: f.metadata["range"] for f in dataclasses.fields(type(params.setpoints))}
        ranges = {"n_set": (lo, hi, "rpm"), "C_r": (0.0, math.inf, "N m"),
                  "T_e": (T_rng[0], T_rng[1], "K"),
                  "g_sox_set": (0.0, 1.0, "-"),
                  "p_c_set": (sp_fields["p_c"][0], sp_fields["p_c"][1], "Pa"),
                  "p_so_set": (sp_fields["p_so"][0], sp_fields["p_so"][1], "Pa")}
        for name in INPUTS:
            if name not in self.inputs and INPUTS[name][2] is None:
                raise InputError(f"{where}: [inputs] {name} is missing ({INPUTS[name][1]} "
                                 f"[{INPUTS[name][0]}])")
        for name, sig in self.inputs.items():
            a, b, unit = ranges[name]
            for v in sig.values():
                if not (math.isfinite(v) and a <= v <= b):
                    u = f" {unit}" if unit != "-" else ""
                    raise InputError(f"{where}: [inputs] {name} takes the value {v:g}{u}, out of range; "
                                     f"allowed [{a:g}, {b:g}]{u}")
        return params


# ---------------------------------------------------------------------------------
#: most rows a time series may have: a row holds about 300 numbers (2.4 kB), so 2e6 rows
#: are about 5 GB of memory and of CSV; a longer run wants a longer output interval
MAX_OUTPUT_ROWS = 2_000_000


#: shortest step of the fixed-step methods and shortest max_step of the adaptive ones [s]: the
#: plant's fastest modes (the engine shaft, the gas volumes of the loop) have time constants of
#: tens of milliseconds; a step of a microsecond resolves them ten thousand times over, and
#: anything shorter only costs time (a step of 1e-300 s would never end)
MIN_STEP = 1e-6
#: most steps of a fixed-step run (duration / step): the step grid of
#: :func:`~cryothermal.solvers.integrators.common.step_grid` holds at most this many times
MAX_FIXED_STEPS = 50_000_000
#: longest simulated time [s]: 1e7 s (116 days) is far beyond any run of a LOX charge (the
#: paper's design mission is 80 h = 2.9e5 s); past it the times' floating-point resolution and
#: the integrators' step controls lose meaning (a duration of 1e308 s overflows)
MAX_DURATION = 1e7


def solver_options(so: dict, duration: float, label=lambda k: f"[solver] {k}") -> SolverOptions:
    """Checked :class:`SolverOptions` from a table of solver entries.

    The one check of the solver options, for a scenario file and for the options
    given on top of it (command line, :meth:`Scenario.replace`).

    Parameters
    ----------
    so : dict
        Entries ``method, rtol, max_step, time_steps, output_interval`` (missing: defaults).
    duration : float
        Simulated time [s] (bounds the number of output rows).
    label : callable
        What an entry is called in a message (``"case.toml: [solver] rtol"``, ``"--rtol"``).
    """
    method = _choice(so.get("method", "bdf"), label("method"), METHODS)
    rtol = _num(so.get("rtol", 1e-6), label("rtol"), lo=1e-12, hi=1e-2)
    max_step = _num(so.get("max_step", 60.0), label("max_step"), lo=MIN_STEP, unit="s")
    steps = so.get("time_steps")
    if isinstance(steps, (list, tuple)):
        # rows as a file gives them (lists) or as a checked scenario keeps them (tuples)
        rows = [list(r) if isinstance(r, tuple) else r for r in steps]
        steps = tuple(tuple(r) for r in _rows(rows, label("time_steps"), 2))
        for k, (_, h) in enumerate(steps):
            _num(h, f"{label('time_steps')}[{k}] step", lo=MIN_STEP, hi=1.0, unit="s")
        n_steps = _fixed_steps(steps, duration)
    elif steps is not None:
        steps = _num(steps, label("time_steps"), lo=MIN_STEP, hi=1.0, unit="s")
        n_steps = duration / steps
    if steps is not None and method in FIXED_STEP and n_steps > MAX_FIXED_STEPS:
        raise InputError(f"{label('time_steps')} would take {n_steps:.3g} steps over {duration:g} s; "
                         f"at most {MAX_FIXED_STEPS:.0e}: give a longer step or a shorter duration")
    if method in FIXED_STEP and steps is None:
        raise InputError(f"{label('method')} = '{method}' needs {label('time_steps').rsplit(' ', 1)[-1]} "
                         f"(a step [s], or [[t_until, step], ...] in a scenario file)")
    out_int = so.get("output_interval")
    if out_int is not None:
        lowest = duration / MAX_OUTPUT_ROWS
        out_int = _num(out_int, label("output_interval"), lo=0.0, lo_open=True, hi=MAX_DURATION, unit="s")
        if out_int < lowest:
            raise InputError(f"{label('output_interval')} = {out_int:g} s would write "
                             f"{duration / out_int:.3g} rows over {duration:g} s; at most "
                             f"{MAX_OUTPUT_ROWS:.0e} rows: allowed >= {lowest:.3g} s")
    return SolverOptions(method, rtol, max_step, steps, out_int)


def _fixed_steps(rows: tuple, duration: float) -> float:
    """Steps of a run of `duration` [s] with the steps ``((t_until, step), ...)`` (the last goes on)."""
    n, t = 0.0, 0.0
    for t_until, h in rows:
        span = max(0.0, min(t_until, duration) - t)
        n += span / h
        t = max(t, min(t_until, duration))
    if t < duration:
        n += (duration - t) / rows[-1][1]
    return n


def scenario_from_dict(d: dict, source: str = "", base_dir: Path | None = None) -> Scenario:
    """Build a :class:`Scenario` from the parsed TOML tables (see the module docstring).

    Raises
    ------
    InputError
        Unknown, missing, mistyped or out-of-range entries, naming source, key,
        value and allowed range.
    """
    src = source or "scenario"
    for sec in d:
        if sec not in SECTIONS:
            raise InputError(f"{src}: unknown section [{sec}]{suggest(sec, SECTIONS)}")
        if not isinstance(d[sec], dict):
            raise InputError(f"{src}: [{sec}] must be a table")
        keys = SECTIONS[sec]
        if keys is None:
            continue
        for k in d[sec]:
            if k not in keys:
                raise InputError(f"{src}: unknown key '{k}' in [{sec}]{suggest(k, keys)}")
    sc = d.get("scenario")
    if sc is None:
        raise InputError(f"{src}: section [scenario] is missing")
    if "duration" not in sc:
        raise InputError(f"{src}: [scenario] duration (the simulated time [s]) is missing")
    duration = _num(sc["duration"], f"{src}: [scenario] duration", lo=0.0, lo_open=True, hi=MAX_DURATION,
                    unit="s")
    name = sc.get("name", Path(source).stem if source else "scenario")
    if not isinstance(name, str):
        raise InputError(f"{src}: [scenario] name must be a string, got {name!r}")
    desc = sc.get("description", "")
    if not isinstance(desc, str):
        raise InputError(f"{src}: [scenario] description must be a string, got {desc!r}")
    params_path = None
    if "parameters" in sc:
        if not isinstance(sc["parameters"], str):
            raise InputError(f"{src}: [scenario] parameters must be a file name, got {sc['parameters']!r}")
        params_path = Path(sc["parameters"])
        if not params_path.is_absolute() and base_dir is not None:
            params_path = base_dir / params_path
    inputs = {k: _signal(k, v, src) for k, v in d.get("inputs", {}).items()}
    overrides = {}
    for sec, tab in d.get("overrides", {}).items():
        if not isinstance(tab, dict):
            raise InputError(f"{src}: [overrides.{sec}] must be a table of parameter values")
        overrides[sec] = dict(tab)
    ctl = d.get("control", {})
    f = None
    if "f" in ctl:
        f = _num(ctl["f"], f"{src}: [control] f", lo=1.0, lo_open=True)
    vent = _choice(ctl.get("vent_law", "scheduled"), f"{src}: [control] vent_law", VENT_LAWS)
    lox = _choice(ctl.get("lox_valve", "on_off"), f"{src}: [control] lox_valve", LOX_VALVES)
    lox0 = _choice(ctl.get("lox_valve_initial", "open"), f"{src}: [control] lox_valve_initial",
                   ("open", "shut"))
    solver = solver_options(d.get("solver", {}), duration, lambda k: f"{src}: [solver] {k}")
    limits = {k: _choice(v, f"{src}: [limits] {k}", LIMIT_ACTIONS)
              for k, v in d.get("limits", {}).items()}
    plots = d.get("output", {}).get("plots", True)
    if not isinstance(plots, bool):
        raise InputError(f"{src}: [output] plots must be true or false, got {plots!r}")
    return Scenario(name=name, duration=duration, inputs=inputs, description=desc,
                    overrides=overrides, parameters=params_path, f=f, vent_law=vent, lox_valve=lox,
                    lox_valve_initial=lox0,
                    solver=solver, plots=plots,
                    limits=limits, source=source)


def example_names() -> list[str]:
    """Names of the example scenarios shipped with the package."""
    return sorted(p.stem for p in EXAMPLES.glob("*.toml"))


def example_path(name: str) -> Path:
    """Path of a shipped example scenario by name (e.g. ``"torque_step"``)."""
    p = EXAMPLES / f"{name}.toml"
    if not p.is_file():
        raise InputError(f"no example scenario '{name}'{suggest(name, example_names())}; "
                         f"the examples are: {', '.join(example_names())}")
    return p


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario file, or a shipped example by name.

    Parameters
    ----------
    path : str or Path
        TOML file, or the name of an example (:func:`example_names`).

    Raises
    ------
    InputError
        Missing or invalid file or entry (file, key, value and allowed range named).
    """
    p = Path(path)
    if not p.exists() and p.suffix == "" and (EXAMPLES / f"{p.name}.toml").is_file():
        p = EXAMPLES / f"{p.name}.toml"
    if not p.exists():
        hint = (f"; the example scenarios are: {', '.join(example_names())}" if p.suffix == "" else "")
        raise InputError(f"scenario file '{p}' not found{hint}")
    d = read_toml(p, "scenario file")
    return scenario_from_dict(d, str(p), p.parent)


__all__ = ["EXAMPLES", "INPUTS", "Scenario", "SolverOptions", "example_names", "example_path",
           "load_scenario", "scenario_from_dict"]
