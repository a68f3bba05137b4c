"""Shared fixtures of an audit run: ``python -m edge_cases.fixtures FOLDER``.

- ``base.npz``: a short run of a two-segment dumbbell (the file cases craft from it);
- ``web.npz``: a short run of a 2 x 2 web;
- model scripts for ``webmbs run``: ``ok_model.py`` (a dumbbell, 60 s default), and faulty
  ones (``bad_import.py``, ``raises_in_build.py``, ``no_build.py``, ``syntax_error.py``,
  ``no_parameters.py``, ``build_returns_none.py``);
- ``cases_module.py``: a cheap study case function for spec files.
"""

from __future__ import annotations

import sys
from pathlib import Path

OK_MODEL = '''"""A small dumbbell for the audit."""
import webmbs as wm
from webmbs.units import deg, km

PARAMETERS = {
    "length": (2 * km, "m", "tether length"),
    "n_segments": (2, "-", "tether segments"),
    "psi0": (10 * deg, "rad", "initial in-plane angle"),
    "mass_b": (500.0, "kg", "end B mass"),
    "material": ("dyneema", "-", "tether material"),
    "duration": (60.0, "s", "default run length"),
}


def build(p):
    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether.from_material(
            wm.material(p["material"]), p["length"], diameter=1e-3, n_segments=p["n_segments"]
        ),
        end_a=wm.PointMass(500.0, "a"),
        end_b=wm.PointMass(p["mass_b"], "b"),
        attitude=wm.Attitude(psi=p["psi0"]),
    )
    return wm.Simulation(system, frame="orbital"), p["duration"]
'''

SLOW_MODEL = OK_MODEL.replace('(60.0, "s"', '(20000.0, "s"').replace(
    'wm.Simulation(system, frame="orbital")',
    'wm.Simulation(system, frame="orbital", solver=wm.SolverSettings(step=0.02, '
    "output_interval=5.0))",
)

BAD_MODELS = {
    "bad_import.py": "import no_such_module_xyz\nPARAMETERS = {}\n\ndef build(p):\n    pass\n",
    "raises_in_build.py": (
        'PARAMETERS = {"x": (1.0, "-", "x")}\n\n\ndef build(p):\n'
        '    raise RuntimeError("boom in build")\n'
    ),
    "no_build.py": 'PARAMETERS = {"x": (1.0, "-", "x")}\n',
    "syntax_error.py": 'PARAMETERS = {"x": (1.0, "-", "x")\n\ndef build(p)\n',
    "no_parameters.py": "def build(p):\n    return None, 1.0\n",
    "build_returns_none.py": 'PARAMETERS = {"x": (1.0, "-", "x")}\n\n\ndef build(p):\n    pass\n',
    "raises_at_import.py": 'raise ValueError("fails at import")\n',
}

CASES_MODULE = '''"""A cheap study case for the audit."""
from webmbs.studies.metrics import declare_metrics


@declare_metrics(y=("m", "scale * x^2"), stable=("", "y < 2"))
def square(x, y0=0.0, z0=0.0, *, scale=1.0):
    y = scale * x * x + y0 + z0
    return {"y": y, "stable": y < 2.0}
'''


def main(folder: Path) -> None:
    import webmbs as wm
    from webmbs.units import deg, km
    from webmbs.web import WebSystem, square_web

    folder.mkdir(parents=True, exist_ok=True)
    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether.from_material(wm.material("dyneema"), 2 * km, diameter=1e-3, n_segments=2),
        end_a=wm.PointMass(500.0, "a"),
        end_b=wm.PointMass(500.0, "b"),
        attitude=wm.Attitude(psi=10 * deg),
    )
    wm.Simulation(system).run(duration=300.0).save(folder / "base.npz")
    mesh = square_web(10.0, 2, material="dyneema", thread_diameter=1e-3)
    web = WebSystem(wm.Orbit.circular(altitude=500 * km), mesh, spin_rate=0.5, hub_mass=5.0)
    sim = wm.Simulation(web, frame="orbital", solver=web.solver("orbital"))
    sim.run(duration=0.1 * web.spin_period).save(folder / "web.npz")
    (folder / "ok_model.py").write_text(OK_MODEL)
    (folder / "slow_model.py").write_text(SLOW_MODEL)
    for name, text in BAD_MODELS.items():
        (folder / name).write_text(text)
    (folder / "cases_module.py").write_text(CASES_MODULE)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
