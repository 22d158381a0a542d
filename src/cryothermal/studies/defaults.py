"""Default grids of the stationary studies and the paper's variant (kept apart so the command
line loads them cheaply)."""

from __future__ import annotations

from typing import NamedTuple

#: f sweep: `F_COUNT` values of f from `F_MIN` to `F_MAX` (step 0.05, so every f prints round)
F_MIN, F_MAX, F_COUNT = 1.05, 2.0, 20
#: f values of the report's sweeps: the same grid as ``sweep-f``'s, so both tables agree
REPORT_F_COUNT = F_COUNT
#: the figures' file formats and the default resolution of raster figures [dots per inch]
FIGURE_FORMATS, FIGURE_DPI = ("png", "svg", "pdf"), 200
#: the design points of the f sweep
SWEEP_POINTS = ("min_power", "max_power")
#: operating map: `TORQUE_COUNT` torques from the lowest torque of the engine map (None: its
#: lowest tabulated load, 0.1 C_max(n) for the design case's map) or `TORQUE_MIN_FRACTION`
#: C_max(n) to C_max(n): the paper's simulations "span the whole Torque-Speed diagram"
TORQUE_MIN_FRACTION, TORQUE_COUNT = None, 8


class VariantChange(NamedTuple):
    """One change of the variant's parameters: where, the value, whose it is, and why."""

    section: str
    key: str
    value: float
    origin: str  # "paper" (the paper says so), "needed" (for the plant to run), "ours" (a choice)
    why: str

    def label(self) -> str:
        """``section.key=value`` as the command line's --variant takes it (2e5, not 200000)."""
        v = self.value
        if abs(v) >= 1e4:
            e = len(str(int(abs(v)))) - 1
            text = f"{v / 10 ** e:g}e{e}"
        else:
            text = f"{v:g}"
        return f"{self.section}.{self.key}={text}"


#: The paper's suggested variant (claim R9): "Should the latter [f] be set at ca 1.1 ÷ 1.15 and
#: the former [the manifold pressure] at 2 bar, providing the engine is suitable to supercharged
#: pressure conditions, the Compressor Loss Factor (CLF) would be even lower, typically 30 % less."
#: Every other set point stays the design case's, except what the plant needs to run at all.
PAPER_VARIANT_CHANGES: tuple[VariantChange, ...] = (
    VariantChange("case", "f", 1.12, "paper", "the paper: f 'at ca 1.1 ÷ 1.15' (1.12, the middle)"),
    VariantChange("setpoints", "p_c", 2.0e5, "paper", "the paper: the closed loop 'at 2 bar'"),
    VariantChange("setpoints", "p_so", 2.6e5, "needed",
                  "not in the paper, needed for the plant to run: O2 flows from the LOX vessel through "
                  "the OSH and the O2 control valve into the manifold, which is at about p_c = 2 bar, so "
                  "the vessel must be above 2 bar plus those pressure drops: 2.6 bar leaves 0.6 bar, as "
                  "the design case's 1.5 bar leaves about 0.5 bar over its 1.05 bar; at 1.5 bar no O2 "
                  "can flow"),
)

#: Our second variant, not the paper's: as above and also the engine-inlet O2 fraction lowered,
#: since at twice the density 23 % would double the O2 excess and with it the O2 in the exhaust
#: and the CO2-vessel pressure; 15 % by mass (19.5 mol%, near air's 21) keeps the O2 excess at full
#: load close to the design case's.  Shown to say what R9 would take, labelled as ours.
OUR_VARIANT_CHANGES: tuple[VariantChange, ...] = PAPER_VARIANT_CHANGES + (
    VariantChange("setpoints", "g_sox", 0.15, "ours",
                  "ours, not the paper's (which keeps 23 %): the same O2 excess in the twice denser "
                  "charge"),
)


def changes_dict(changes: tuple[VariantChange, ...]) -> dict[str, dict[str, float]]:
    """The changes as ``{section: {key: value}}`` (what :meth:`Parameters.replace` takes)."""
    out: dict[str, dict[str, float]] = {}
    for c in changes:
        out.setdefault(c.section, {})[c.key] = c.value
    return out


def changes_text(changes: tuple[VariantChange, ...]) -> str:
    """The changes in one line: ``case.f=1.12 (the paper: ...); ...``."""
    return "; ".join(f"{c.label()} ({c.why})" for c in changes)


#: the paper's variant as parameter changes (``cryothermal report`` computes it by default)
DEFAULT_VARIANT = changes_dict(PAPER_VARIANT_CHANGES)
#: our second variant (R9's note: what it would take)
OUR_VARIANT = changes_dict(OUR_VARIANT_CHANGES)

#: default number of samples and seed of the robustness study's Latin hypercube
ROBUSTNESS_SAMPLES, ROBUSTNESS_SEED = 64, 20261215
#: the grid of each sample: coarser than the report's (16 f values, 6 speeds x 8 torques), fine
#: enough for every claim (minima over f and over torque need three points around them)
ROBUSTNESS_GRID = {"f": (1.05, 1.1, 1.15, 1.2, 1.3, 1.4, 1.5, 1.6), "speeds": (1500.0, 2250.0, 3000.0),
                   "torque_count": 6}
