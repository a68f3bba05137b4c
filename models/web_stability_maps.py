"""Stability maps of a spinning web (thesis ch. 6) at full size: a Latin-hypercube study on Dask.

The reference web (20 m square, 0.5 mm Dyneema threads, 10 x 10 cells, 121 nodes, 10 kg
hub, 500 km orbit; ``webmbs.web.reference``) with one robot crawling from the hub to the
middle of an edge and back at 0.5 m/s, over four parameters: web (thread) mass 0.05-2 kg and
robot mass 0.05-5 kg on log scales, spin rate 0.2-1 rad/s and corner-satellite mass
0.5-5 kg. Each case is one ``webmbs.studies.web_stability_case`` run of 10 spin periods with
the implicit slack-web solver, judged by the centre-of-mass offset and stopped once that
verdict is reached; 200 cases (--quick: 4 cases of a quarter spin on a 4 x 4 web). The
cases run in parallel on a local Dask cluster, one worker process per core; the study
folder keeps a file per case, so a run that is stopped and started again resumes. The
results are on the documentation's stability-maps page (docs/maps.md).

The study is the spec file ``models/web_maps.toml`` (``webmbs study models/web_maps.toml``
runs it too); this script runs it into ``--out``. It writes the study table (``study.csv``,
units in the headers), the four thesis pair maps (web mass against robot mass, against
spin rate and against satellite mass; robot mass against spin rate), coloured by the
fraction of stable cases, and the sensitivity tables (Spearman rank correlations, stable
fraction per parameter bin).

python models/web_stability_maps.py [--quick] [--out DIR]      (about 12 min on 2 cores)
"""

import time
from pathlib import Path

from webmbs.cli import script_args
from webmbs.studies import load_spec, run_spec

SPEC = Path(__file__).with_name("web_maps.toml")

if __name__ == "__main__":  # the Dask workers import this file; only the main process runs
    args = script_args(__doc__)
    start = time.perf_counter()
    spec = load_spec(SPEC, quick=args.quick, dry=False)
    folder = args.out / ("web_stability_maps-quick" if args.quick else "web_stability_maps")
    table, paths = run_spec(spec, out=folder, workers=2 if args.quick else None)
    print(table.summary())
    print(paths["markdown"].read_text())
    print(
        f"wall time {time.perf_counter() - start:.1f} s; wrote {paths['csv']}, "
        f"{', '.join(map(str, paths['maps']))}"
    )
