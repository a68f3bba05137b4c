"""The validation and benchmark tables, made from the JSON files in docs/data/.

The one place that turns ``webmbs validate --json`` and ``webmbs bench --json`` output into
Markdown: the documentation site renders its full tables with it at build time
(``docs/hooks.py``), and this script writes the README's headline tables. Refresh the data,
then the README (the site needs no step of its own)::

    webmbs validate --json docs/data/validation.json
    webmbs bench --json docs/data/bench.json
    python tools/readme_tables.py            # --check: exit 1 if the README is out of date

A table sits between ``<!-- NAME -->`` and ``<!-- /NAME -->`` (a lone ``<!-- NAME -->``
is filled the first time); ``NAME`` is a key of :data:`TABLES`.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"
README = ROOT / "README.md"

# The README's headline rows, by name (a name missing from the JSON is an error).
HEADLINE_CHECKS = (
    "libration_small_period",
    "libration_psi_vs_lagrangian",
    "eccentric_pitch",
    "massive_tension_convergence_order",
    "deployment_angle_c025_path",
    "mmet_spinup_angular_momentum",
    "release_apogee_hanging_tether",
    "co_rotating_taut_web_position_error",
    "robots_conserve_angular_momentum_asymmetric",
    "spin_tension_mesh_richardson",
    "env_j2_raan_rate",
    "env_drag_circular_decay",
    "env_edt_constant_current_decay",
    "contact_drop_gravity_restitution",
    "capture_frictionless_angular_momentum",
    "stowed_web_spin_vs_momentum",
)
HEADLINE_BENCH = (
    "dumbbell_10_orbits",
    "tether_100_segments_1_orbit",
    "mmet_spinup_0.1_orbit",
    "deploy_5_segments_1_orbit",
    "tether_100_segments_1_orbit_environment_all",
    "net_capture_625_nodes_0.02_s",
    "web_400_nodes_1_spin",
    "web_400_nodes_4_robots_1_spin",
    "web_400_nodes_4_robots_spins_2_10",
    "web_10001_nodes_100_steps_implicit_after_startup",
    "study_4_cases_2_workers",
)


def cell(text: str) -> str:
    """A Markdown table cell: pipes escaped."""
    return text.replace("|", "\\|")


def check_row(r: dict) -> str:
    """One validation check as a table row."""
    return (
        f"| `{r['name']}` | {cell(r['quantity'])} | {r['measured']:.6g} {r['unit']} | "
        f"{r['reference']:.6g} | {r['rel_error']:.1e} | {r['tolerance']:.0e} | "
        f"{'pass' if r['passed'] else '**FAIL**'} |"
    )


def validation_table(rows: list[dict]) -> str:
    """Every validation check: measured, reference, relative error, tolerance, verdict."""
    lines = [
        "| check | quantity | measured | reference | rel. error | tolerance | |",
        "|---|---|---|---|---|---|---|",
    ]
    return "\n".join(lines + [check_row(r) for r in rows])


def validation_summary(rows: list[dict]) -> str:
    """One sentence: how many checks passed."""
    passed = sum(r["passed"] for r in rows)
    verdict = "all pass" if passed == len(rows) else f"**{len(rows) - passed} FAIL**"
    return f"{len(rows)} checks, {verdict}."


def validation_headline(rows: list[dict]) -> str:
    """The summary and the :data:`HEADLINE_CHECKS` rows."""
    table = validation_table(pick(rows, HEADLINE_CHECKS))
    return f"{validation_summary(rows)}\n\n{table}"


def validation_sources(rows: list[dict]) -> str:
    """Every check's reference and the reason for its tolerance."""
    lines = ["| check | reference (source) | why this tolerance |", "|---|---|---|"]
    for r in rows:
        source, reason = (
            cell(r.get(k) or "").replace("\n", " ") for k in ("source", "tolerance_reason")
        )
        lines.append(f"| `{r['name']}` | {source} | {reason} |")
    return "\n".join(lines)


def per_period(r: dict) -> str:
    """Wall time per orbit, or per spin for a web (and after its start-up where measured),
    or per simulated second of a capture (against its free flight)."""
    if r.get("ratio_vs_no_contact") is not None:
        return (
            f"{r['wall_per_simulated_s']:.0f} per simulated s, x{r['ratio_vs_no_contact']:.2f} "
            "the net in free flight"
        )
    per_spin = r.get("wall_per_spin_s")
    per = f"{r['wall_per_orbit_s']:.4f}" if per_spin is None else f"{per_spin:.1f} per spin"
    if r.get("wall_per_spin_after_startup_s") is not None:
        per += f" ({r['wall_per_spin_after_startup_s']:.2g} after start-up)"
    if r.get("ratio_vs_taut") is not None:
        first, last = r["timed_spins"]
        per += f" over spins {first + 1:.0f}-{last:.0f}, x{r['ratio_vs_taut']:.0f} the taut web"
    if r.get("ratio_vs_unperturbed") is not None:
        per += f", x{r['ratio_vs_unperturbed']:.2f} the unperturbed run"
    return per


def target(r: dict) -> str:
    """The case's wall-time target and whether it was met ("" without one)."""
    if r["target_wall_s"] is None:
        return ""
    return f"<= {r['target_wall_s']:g} s: {'met' if r['within_target'] else '**missed**'}"


def floor_cell(r: dict) -> str:
    """Cost per RK44 step against the compiled floor, and the wall ratio at equal accuracy."""
    ratio = r.get("step_ratio_vs_floor")
    floor = (
        "n/a"
        if ratio is None
        else f"{r['rk44_us_per_step']:.0f} / {r['floor_us_per_step']:.1f} = {ratio:.1f}x"
    )
    if r.get("ratio_vs_floor") is not None:
        floor += f"; equal accuracy: {r['ratio_vs_floor']:.2f}x"
    return floor


def cores_cell(r: dict) -> str:
    """The speed-up on the second core, where measured."""
    if r.get("speedup_2_threads") is not None:
        return f"2 threads: x{r['speedup_2_threads']:.2f}"
    if r.get("speedup_2_workers") is not None:
        return f"2 workers: x{r['speedup_2_workers']:.2f}"
    return ""


def bench_row(r: dict) -> str:
    """One benchmark case as a table row."""
    return (
        f"| `{r['name']}` | {r.get('nodes', r['n_nodes'])} | {r['method']}, "
        f"{r['step_s']:.3g} s | {r['wall_s']:.3f} | {per_period(r)} | {r['steps']} | "
        f"{r['real_time_factor']:.3g} | {r['ratio_vs_scipy_analytic']:.2f} | {floor_cell(r)} | "
        f"{target(r)} | {cores_cell(r)} |"
    )


# A 1-minute load average above this on the 2-core machine means another job ran: the bench's
# own single-core cases hold it near 1 (measured 0.9-1.3 on an idle machine, where the study's
# two workers still gave x1.82), and a second job adds about 1 more.
BUSY_LOAD = 1.5


def load_note(rows: list[dict]) -> str:
    """A warning line when the rows that record the machine's load found it busy, else ""."""
    loads = [r["cpu_load_1min"] for r in rows if r.get("cpu_load_1min") is not None]
    if not loads or max(loads) <= BUSY_LOAD:
        return ""
    return (
        f"**Measured on a busy machine**: load average {min(loads):.1f}-{max(loads):.1f} "
        "before the rows that record it (`cpu_load_1min`), so the wall times are longer than "
        "on an idle machine and the speed-ups on the second core mean little.\n\n"
    )


def bench_table(rows: list[dict]) -> str:
    """Every benchmark case: wall time, steps, real-time factor and the comparisons."""
    lines = [
        "| case | nodes | method, h | wall [s] | per orbit (web: per spin) [s] | steps | "
        "real-time factor | x scipy | RK44 vs floor [us/step]; wall vs floor | target | "
        "2 cores |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    return load_note(rows) + "\n".join(lines + [bench_row(r) for r in rows])


def bench_headline(rows: list[dict]) -> str:
    """The :data:`HEADLINE_BENCH` rows: wall time, per orbit or spin, real-time factor."""
    lines = [
        "| case | nodes | method, h | wall [s] | per orbit (web: per spin) [s] | "
        "real-time factor | 2 cores |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in pick(rows, HEADLINE_BENCH):
        lines.append(
            f"| `{r['name']}` | {r.get('nodes', r['n_nodes'])} | {r['method']}, "
            f"{r['step_s']:.3g} s | {r['wall_s']:.3f} | {per_period(r)} | "
            f"{r['real_time_factor']:.3g} | {cores_cell(r)} |"
        )
    return load_note(rows) + "\n".join(lines)


def pick(rows: list[dict], names: tuple[str, ...]) -> list[dict]:
    """The rows named, in that order; a name missing from the data raises KeyError."""
    by_name = {r["name"]: r for r in rows}
    missing = [n for n in names if n not in by_name]
    if missing:
        raise KeyError(f"rows {missing} are not in the data (names: {sorted(by_name)})")
    return [by_name[n] for n in names]


# marker name -> (JSON file in docs/data, table function)
TABLES: dict[str, tuple[str, Callable[[list[dict]], str]]] = {
    "validation table": ("validation.json", validation_table),
    "validation headline": ("validation.json", validation_headline),
    "validation summary": ("validation.json", validation_summary),
    "validation sources": ("validation.json", validation_sources),
    "bench table": ("bench.json", bench_table),
    "bench headline": ("bench.json", bench_headline),
}


def marker_pattern(marker: str) -> re.Pattern[str]:
    """``<!-- marker -->...<!-- /marker -->``, or a lone ``<!-- marker -->``."""
    return re.compile(rf"<!-- {marker} -->.*?<!-- /{marker} -->|<!-- {marker} -->", re.S)


def render(text: str, data: Path = DATA) -> str:
    """``text`` with every table marker it holds filled from the JSON files in ``data``."""
    for marker, (name, make) in TABLES.items():
        pattern = marker_pattern(marker)
        if pattern.search(text):
            table = make(json.loads((data / name).read_text()))
            block = f"<!-- {marker} -->\n{table}\n<!-- /{marker} -->"
            text = pattern.sub(lambda _, b=block: b, text, count=1)
    return text


def main(argv: list[str] | None = None) -> int:
    """Write the README's tables (``--check``: only say whether they are up to date)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if README.md is stale")
    args = parser.parse_args(argv)
    text = README.read_text()
    new = render(text)
    if args.check:
        if new != text:
            print("README.md tables differ from docs/data/*.json: run tools/readme_tables.py")
            return 1
        return 0
    README.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
