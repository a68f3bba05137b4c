"""Stability of a spinning web against asymmetry (thesis ch. 6): uneven corners and threads.

A 20 m square Dyneema web (0.5 mm threads, 6 x 6 cells; 4 x 4 with --quick) with 2 kg
corner satellites and a 10 kg hub spins at 0.5 rad/s on a 500 km orbit (orbital frame),
no robots. Three sweeps, three spin periods each:

- ``corners``: corner 0's satellite from 2 kg (balanced) to 4 kg, the others 2 kg;
- ``threads``: the threads of one half of the web (x < 0) thicker than the other half's
  0.5 mm, by a diameter ratio of 1 to 3 (more mass and stiffness on one side);
- ``unbraced``: corner 0 from 2 to 4 kg on the plain grid, started at its rest shape.

A plain square grid (no diagonals, radials or corner tethers) has no shear stiffness: with
unequal masses it is a mechanism, and ``centrifugal_equilibrium`` finds no spin equilibrium
(``EquilibriumError``; also for uneven threads). So the first two sweeps brace the web with
corner tethers (``square_web(..., corner_tethers=True)``, hub-to-corner threads of the same
section) and start it at its equilibrium, and the third runs the plain grid with
``pretension=False`` (it snaps taut from its rest shape). Diagonals would brace it too, but
crossing diagonals leave a quarter of the threads slack in the equilibrium. The web's
centre of mass moves off the hub by the imbalance from t = 0 (a statically uneven web), so
the tables give the offset at the start, its largest and at the end. RK44 at three times
the threads' axial step (``webmbs.web.study.explicit_solver``). The script writes the
centre-of-mass offsets and the table of each sweep (``web_stability_asymmetry_<sweep>``).

python models/web_stability_asymmetry.py [--quick] [--out DIR]
"""

import dataclasses
import time

import numpy as np

import webmbs as wm
from webmbs.cli.scripting import script_args
from webmbs.units import km
from webmbs.web import WebSystem, square_web
from webmbs.web.study import stability_sweep

args = script_args(__doc__)
start = time.perf_counter()

divisions = 4 if args.quick else 6
orbit = wm.Orbit.circular(altitude=500 * km)
braced = square_web(
    20.0, divisions, material="dyneema", thread_diameter=0.5e-3, corner_tethers=True
)
plain = square_web(20.0, divisions, material="dyneema", thread_diameter=0.5e-3)
left = braced.positions[braced.threads].mean(axis=1)[:, 0] < 0.0  # threads on the x < 0 half


def web(mesh, corner0: float = 2.0, pretension: bool = True) -> WebSystem:
    """The web with corner 0's satellite of ``corner0`` [kg], the others 2 kg."""
    return WebSystem(
        orbit,
        mesh,
        spin_rate=0.5,  # [rad/s]
        corner_masses=(corner0, 2.0, 2.0, 2.0),
        hub_mass=10.0,
        damping_ratio=0.05,
        pretension=pretension,
    )


def uneven_threads(ratio: float) -> WebSystem:
    """The braced web with the x < 0 half's thread diameters ``ratio`` times the rest."""
    area = braced.thread_area * np.where(left, ratio**2, 1.0)
    return web(dataclasses.replace(braced, thread_area=area))


quick = args.quick
duration = (0.3 if quick else 3.0) * web(braced).spin_period
studies = {
    "corners": (
        "corner 0 mass",
        "kg",
        [2.0, 3.0] if quick else [2.0, 2.2, 2.5, 3.0, 4.0],
        lambda m: web(braced, corner0=m),
    ),
    "threads": (
        "diameter ratio x<0 : x>0",
        "",
        [1.0, 2.0] if quick else [1.0, 1.5, 2.0, 3.0],
        uneven_threads,
    ),
    "unbraced": (
        "corner 0 mass (plain grid, no pretension)",
        "kg",
        [2.0, 3.0] if quick else [2.0, 2.5, 4.0],
        lambda m: web(plain, corner0=m, pretension=False),
    ),
}
for name, (parameter, unit, values, build) in studies.items():
    sweep = stability_sweep(
        parameter,
        unit,
        values,
        build,
        duration=duration,
        progress=lambda case: print(case.summary(), flush=True),
    )
    paths = sweep.write(args.out, f"web_stability_asymmetry_{name}")
    print(f"\n{name}:\n{sweep.table_markdown()}")
    print(f"wrote {', '.join(map(str, paths.values()))}\n")
print(f"wall time {time.perf_counter() - start:.1f} s")
