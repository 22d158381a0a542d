"""Build the evaporator coil's two small property tables from CoolProp's HEOS.

Run: ``python scripts/build_evaporator_transport.py`` (a second; needs CoolProp).
Writes ``src/cryothermal/properties/data/evaporator_transport.npz``:

* saturated liquid CO2 from its triple point (+1 mK) to 270 K on 30 nodes: viscosity
  [Pa s] (Fenghour et al. 1998) and thermal conductivity [W/(m K)] (Scalabrin et al. 2006),
  the film of the condensing CO2 on the coil;
* the surface tension of O2 [N/m] from 60 to 150 K on 19 nodes (Mulero et al. 2012), for
  Cooper's boiling correlation inside the coil.

Both are smooth, so the coil interpolates them linearly (within 0.1 % of HEOS, see
:mod:`cryothermal.plant.evaporator`).  Shipping them means the coil, and with it a study
on the property tables, does not import CoolProp (2-3 s at the first point of a process).
``tests/test_coil_and_ranges.py`` checks the file against CoolProp.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "src/cryothermal/properties/data/evaporator_transport.npz"


def compute() -> dict[str, np.ndarray]:
    """The tables' arrays from CoolProp (the same nodes as the file)."""
    import CoolProp
    import CoolProp.CoolProp as CP

    st = CP.AbstractState("HEOS", "CO2")
    T_l = np.linspace(st.Ttriple() + 1e-3, 270.0, 30)
    mu_l, k_l = np.empty_like(T_l), np.empty_like(T_l)
    for i, t in enumerate(T_l):
        st.update(CP.QT_INPUTS, 0.0, t)
        mu_l[i], k_l[i] = st.viscosity(), st.conductivity()
    T_s = np.linspace(60.0, 150.0, 19)
    sigma = np.array([CP.PropsSI("I", "T", t, "Q", 0, "O2") for t in T_s])
    return dict(T_l=T_l, mu_l=mu_l, k_l=k_l, T_sigma=T_s, sigma_O2=sigma,
                coolprop_version=np.array(CoolProp.__version__))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(OUT))
    args = ap.parse_args()
    np.savez(args.out, **compute())
    print(f"wrote {args.out} ({Path(args.out).stat().st_size / 1e3:.1f} kB)")


if __name__ == "__main__":
    main()
