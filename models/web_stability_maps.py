"""Stability maps of a spinning web (thesis ch. 6): a Latin-hypercube study on Dask.

The reference web (20 m square, 0.5 mm Dyneema threads, 4 x 4 cells, 10 kg hub, 500 km
orbit; ``webmbs.web.reference``) with one robot crawling from the hub to the middle of an
edge, over four parameters: web (thread) mass 0.05-2 kg and robot mass 0.05-5 kg on log
scales, spin rate 0.2-1 rad/s and corner-satellite mass 0.5-5 kg. Each case is one
``webmbs.studies.cases.web_stability_case`` run (one spin period, RK44 at three times the
threads' axial step) judged by ``web_stability``: 1.5-14 s a case, the 40 cases in 135 s
on 2 cores (measured; --quick: 4 cases of a quarter spin, 13 s). The cases run in
parallel on a local Dask cluster, one worker process per core; the study folder keeps a
file per case, so a run that is stopped and started again resumes.

Writes the study table (``study.csv``, units in the headers), the four thesis pair maps
(web mass against robot mass, against spin rate and against satellite mass; robot mass
against spin rate), coloured by the fraction of stable cases, and the sensitivity tables
(Spearman rank correlations, stable fraction per parameter bin). The same study as a spec
file: ``models/web_maps.toml`` (``webmbs study models/web_maps.toml``).

python models/web_stability_maps.py [--quick] [--out DIR]
"""

import time

from webmbs.cli.scripting import script_args
from webmbs.studies import Parameter, latin_hypercube, run_study
from webmbs.studies.cases import web_stability_case
from webmbs.studies.maps import stability_maps
from webmbs.studies.sensitivity import write_sensitivity

PARAMETERS = [
    Parameter("web_mass", "kg", 0.05, 2.0, log=True),
    Parameter("robot_mass", "kg", 0.05, 5.0, log=True),
    Parameter("spin_rate", "rad/s", 0.2, 1.0),
    Parameter("satellite_mass", "kg", 0.5, 5.0),
]
PAIRS = [
    ("web_mass", "robot_mass"),
    ("web_mass", "spin_rate"),
    ("robot_mass", "spin_rate"),
    ("web_mass", "satellite_mass"),
]

if __name__ == "__main__":  # the Dask workers import this file; only the main process runs
    args = script_args(__doc__)
    start = time.perf_counter()
    design = latin_hypercube(PARAMETERS, n=4 if args.quick else 40, seed=2010)
    folder = args.out / ("web_stability_maps-quick" if args.quick else "web_stability_maps")
    table = run_study(
        web_stability_case,
        design,
        folder,
        fixed={"divisions": 4, "spins": 0.25 if args.quick else 1.0},
        n_workers=2 if args.quick else None,
    )
    maps = stability_maps(table, folder, pairs=PAIRS, metric="stable")
    tables = write_sensitivity(table, folder)
    print(table.summary())
    print(tables["markdown"].read_text())
    print(
        f"wall time {time.perf_counter() - start:.1f} s; wrote {folder / 'study.csv'}, "
        f"{', '.join(map(str, maps))}"
    )
