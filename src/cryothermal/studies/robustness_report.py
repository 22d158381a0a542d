"""Files of the robustness study: CSV tables with units, figures and a self-contained HTML page.

=============================  ==========================================================
``robustness.html``            the page: how it was run, per-claim fractions, spreads,
                               driving parameters, figures embedded
``robustness_claims.csv``      per claim: fraction of samples holds / partly / not
                               reproduced / not evaluable
``robustness_outputs.csv``     per key output: spread (5/50/95 %, min, max, SI units) and
                               the Spearman rank correlation with each parameter
``robustness_samples.csv``     one row per sample: parameter values, verdicts, outputs
``robustness_points.csv``      every stationary point of every sample
``robustness_ranges.csv``      the uncertain parameters: range, unit, source
``units.csv``                  every column of the tables: SI unit, display unit, meaning
``figures/robustness_*.png``   the figures
=============================  ==========================================================
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .. import __version__
from ..io import atomic_write_bytes, atomic_write_text, figure_png
from .calibration import sampled
from .claim_tools import VERDICTS
from .claims import KINDS
from .defaults import FIGURE_DPI
from .figures import figure_bytes
from .report import CSS
from .robustness import CLAIM_IDS, OUTPUTS, RobustnessResult
from .tables import write_units
from .validate import output_dir

_COLOURS = {"holds": "#4caf50", "partly": "#f0b429", "not reproduced": "#d9534f", "not evaluable": "#aaaaaa"}


def _display(name: str, v):
    """An output in its display unit."""
    for n, _u, disp, k, _m in OUTPUTS:
        if n == name:
            return (np.asarray(v, float) - 273.15) if k is None else np.asarray(v, float) * k, disp
    return np.asarray(v, float), ""


def fig_claims(res: RobustnessResult) -> Figure:
    fig = Figure(figsize=(7.0, 3.6))
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.14, top=0.88)
    ax = fig.add_subplot()
    x = np.arange(len(CLAIM_IDS))
    bottom = np.zeros(len(x))
    c = res.claims.set_index("claim").reindex(CLAIM_IDS)
    for v in VERDICTS:
        h = c[v.replace(" ", "_")].to_numpy(float)
        ax.bar(x, h, bottom=bottom, color=_COLOURS[v], label=v, width=0.7)
        bottom += h
    ax.set_xticks(x, CLAIM_IDS)
    ax.set_ylabel("fraction of samples")
    ax.set_ylim(0, 1.15)
    ax.set_yticks([0, 0.25, 0.5, 0.75, 1.0])
    ax.set_title(f"Verdict of each claim over {len(res.samples)} samples", fontsize=9)
    ax.legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, 1.0))
    return fig


def fig_rho(res: RobustnessResult) -> Figure:
    paths = [u.path for u in sampled()]
    o = res.outputs.set_index("output")
    m = np.array([[o.loc[n].get(f"rho {p}", np.nan) for p in paths] for n, *_ in OUTPUTS], float)
    fig = Figure(figsize=(7.6, 4.2))
    fig.subplots_adjust(left=0.2, right=0.98, bottom=0.33, top=0.93)
    ax = fig.add_subplot()
    im = ax.imshow(m, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(paths)), paths, rotation=40, ha="right", fontsize=7)
    ax.set_yticks(range(len(OUTPUTS)), [n for n, *_ in OUTPUTS], fontsize=7)
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            if np.isfinite(m[i, j]):
                ax.text(j, i, f"{m[i, j]:.2f}", ha="center", va="center", fontsize=6,
                        color="white" if abs(m[i, j]) > 0.6 else "black")
    fig.colorbar(im, ax=ax, fraction=0.03)
    ax.set_title("Spearman rank correlation of each output with each parameter", fontsize=9)
    return fig


def fig_spread(res: RobustnessResult) -> Figure:
    fig = Figure(figsize=(9.0, 4.0))
    fig.subplots_adjust(left=0.05, right=0.99, bottom=0.08, top=0.86, wspace=0.6)
    for k, (name, _u, _d, _f, _m) in enumerate(OUTPUTS):
        ax = fig.add_subplot(1, len(OUTPUTS), k + 1)
        y, disp = _display(name, res.samples[name])
        y = y[np.isfinite(y)]
        if y.size:
            ax.boxplot(y, widths=0.6)
            ax.plot(np.ones(y.size) + np.linspace(-0.15, 0.15, y.size), y, ".", ms=2, color="0.4")
        ax.set_xticks([])
        ax.set_title(f"{name}\n[{disp}]", fontsize=7)
        ax.tick_params(labelsize=6)
    fig.suptitle("Spread of the key outputs over the samples", fontsize=9)
    return fig


def _resumed(res: RobustnessResult) -> str:
    st = res.checkpoint or {}
    if not st.get("reused"):
        return ""
    return f" ({st['reused']} of {st['total']} points reused from the checkpoint of an earlier run)"


def _e(x) -> str:
    return html.escape(str(x), quote=True)


def _table(df: pd.DataFrame, id_: str, fmt=None) -> str:
    head = "".join(f"<th>{_e(c)}</th>" for c in df.columns)
    body = []
    for r in df.itertuples(index=False):
        cells = [(fmt(c, v) if fmt else v) for c, v in zip(df.columns, r)]
        body.append("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in cells) + "</tr>")
    return f'<table id="{id_}"><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody></table>'


def _outputs_display(res: RobustnessResult) -> pd.DataFrame:
    rows = []
    for r in res.outputs.to_dict("records"):
        name = r["output"]
        vals = {k: _display(name, r.get(k, np.nan))[0] for k in ("p5", "p50", "p95")}
        rhos = {k[4:]: v for k, v in r.items() if k.startswith("rho ") and np.isfinite(v)}
        top = sorted(rhos.items(), key=lambda kv: -abs(kv[1]))[:3]
        rows.append({"output": name, "unit": _display(name, 0)[1],
                     "5 %": f"{vals['p5']:.4g}", "median": f"{vals['p50']:.4g}", "95 %": f"{vals['p95']:.4g}",
                     "driven by (Spearman rho)": ", ".join(f"{p} {v:+.2f}" for p, v in top),
                     "samples solved": r["solved"]})
    return pd.DataFrame(rows)


def _claims_display(res: RobustnessResult) -> pd.DataFrame:
    c = res.claims.copy()
    c.insert(1, "kind", [KINDS[i][0] for i in c["claim"]])
    for v in VERDICTS:
        c[v.replace(" ", "_")] = [f"{x:.0%}" for x in c[v.replace(" ", "_")]]
    names = {v.replace(" ", "_"): v for v in VERDICTS}
    return c.rename(columns={**names, "most_often_not_reproduced": "part most often not reproduced "
                                                                  "(# stands for the sample's values)"})


def _html(res: RobustnessResult, figs: dict[str, bytes], fmt: str = "png", suffix: str = ".csv") -> str:
    g = res.grid
    ranges = pd.DataFrame([{"parameter": u.path, "low": f"{u.lo:g}", "high": f"{u.hi:g}", "unit": u.unit,
                            "source or reasoning": u.source} for u in sampled()])
    imgs = "".join(f'<figure id="{_e(k)}"><img src="data:image/png;base64,{base64.b64encode(b).decode()}" '
                   f'alt="{_e(k)}"><figcaption><code>figures/{_e(k)}.{_e(fmt)}</code></figcaption></figure>'
                   for k, b in figs.items())
    warn = ('<p class="warning">The run was interrupted: the verdicts use only the points computed; run '
            "the same command with <code>--resume</code>.</p>") if res.interrupted else ""
    return "\n".join([
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>cryothermal: robustness of the '
        f"claims</title><style>{CSS}figure{{width:auto;max-width:100%}}</style></head><body>",
        "<h1>Robustness of the claims to what we do not know</h1>", warn,
        f"<p>cryothermal {__version__}; {len(res.samples)} Latin-hypercube samples (scipy.stats.qmc, seed "
        f"<code>{res.seed}</code>) of the {len(ranges)} uncertain parameters below, drawn together; each "
        f"sample through the whole claims evaluation on a grid coarser than the report's: f sweep at "
        f"f = {_e(', '.join(f'{v:g}' for v in g.get('f', ())))} at the min- and max-power points, map and "
        f"the paper's variant's map at n = {_e(', '.join(f'{v:g}' for v in g.get('speeds', ())))} rpm with "
        f"{g.get('torque_count')} torques from the engine map's lowest to C_max(n). "
        f"{int(res.samples['points_ok'].sum())} of {int(res.samples['points'].sum())} points solved; "
        f"{res.seconds:.0f} s{_e(_resumed(res))}.</p>",
        "<h2>Uncertain parameters</h2>", _table(ranges, "ranges"),
        "<h2>Claims: fraction of samples per verdict</h2>", _table(_claims_display(res), "claims-robustness"),
        "<h2>Key outputs: spread and what drives it</h2>", _table(_outputs_display(res), "outputs"),
        f"<p>Spread in display units; the three parameters with the largest |rho| are named. With "
        f"{len(res.samples)} samples a |rho| below about {2 / max(1, len(res.samples) - 1) ** 0.5:.2f} "
        f"(two standard errors of a rank correlation) cannot be told from chance.</p>",
        '<div class="figs">' + imgs + "</div>",
        f"<h2>Files</h2><p><code>robustness_samples{suffix}</code> (one row per sample), "
        f"<code>robustness_claims{suffix}</code>, <code>robustness_outputs{suffix}</code>, "
        f"<code>robustness_points{suffix}</code> (every point), <code>robustness_ranges.csv</code>; the SI "
        "unit and meaning of every column in <code>units.csv</code>.</p>",
        "</body></html>"])


def _columns(res: RobustnessResult) -> dict[str, tuple[str, str]]:
    """Unit and meaning of every column of the robustness tables that is not a study symbol."""
    cols = {u.path: (u.unit, f"uncertain parameter {u.path} of the sample") for u in sampled()}
    cols |= {n: (u, m) for n, u, _d, _f, m in OUTPUTS}
    cols |= {c: ("", f"verdict of claim {c} in the sample") for c in CLAIM_IDS}
    cols |= {f"{c} fails": ("", f"the parts of claim {c} not reproduced in the sample") for c in CLAIM_IDS}
    cols |= {v.replace(" ", "_"): ("-", f"fraction of the samples in which the claim's verdict is '{v}'")
             for v in VERDICTS}
    cols |= {"sample": ("", "number of the sample"), "points": ("", "stationary points of the sample"),
             "points_ok": ("", "of them solved"), "samples": ("", "number of samples"),
             "claim": ("", "claim of the paper"), "most_often_not_reproduced": ("", "the failing part seen "
                                                                                "most often, and how often"),
             "output": ("", "key output"), "unit": ("", "SI unit of the output and of its spread"),
             "solved": ("", "samples in which the output was computed")}
    cols |= {k: ("(unit)", f"{k} of the output over the samples, in the row's unit")
             for k in ("p5", "p50", "p95", "min", "max")}
    cols |= {f"rho {u.path}": ("-", f"Spearman rank correlation of the output with {u.path}")
             for u in sampled()}
    return cols


def write_robustness(out_dir: str | Path, res: RobustnessResult, fmt: str = "png",
                     dpi: int = FIGURE_DPI, table_format: str = "csv") -> Path:
    """Write the tables (their units in ``units.csv``), the figures and ``robustness.html``.

    The figure files are in `fmt` (png, svg or pdf) at `dpi`; the report embeds them as PNG.
    The tables are in `table_format` (csv, parquet or netcdf: :mod:`cryothermal.table_formats`).
    """
    from ..table_formats import SUFFIXES, check_format
    from ..table_formats import write_table as write_in
    table_format = check_format(table_format, "table_format")
    out = output_dir(out_dir)
    output_dir(out / "figures", "out_dir")
    extra = _columns(res)
    for stem, df in (("robustness_samples", res.samples), ("robustness_claims", res.claims),
                     ("robustness_outputs", res.outputs)):
        write_in(df, out / f"{stem}.csv", table_format, extra=extra)
    write_in(res.points, out / "robustness_points.csv", table_format)
    cols = [*res.samples.columns, *res.claims.columns, *res.outputs.columns, *res.points.columns]
    write_units(cols, out / "units.csv", extra)
    rng = pd.DataFrame([{"parameter": u.path, "lo": u.lo, "hi": u.hi, "unit": u.unit, "source": u.source}
                        for u in sampled()])
    atomic_write_text(out / "robustness_ranges.csv", rng.to_csv(index=False, lineterminator="\n"))
    drawn = {"robustness_claims": fig_claims(res), "robustness_rho": fig_rho(res),
             "robustness_spread": fig_spread(res)}
    for k, fig in drawn.items():
        atomic_write_bytes(out / "figures" / f"{k}.{fmt}", figure_bytes(fig, fmt, dpi))
    return atomic_write_text(out / "robustness.html",
                             _html(res, {k: figure_png(f, dpi) for k, f in drawn.items()}, fmt,
                                   SUFFIXES[table_format]))


__all__ = ["write_robustness"]
