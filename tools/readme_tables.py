"""Write the validation and benchmark tables of README.md from the JSON files.

webmbs validate --json out/validation.json && webmbs bench --json out/bench.json
python tools/readme_tables.py
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from webmbs.validate.runner import markdown_cell

ROOT = Path(__file__).resolve().parents[1]


def validation_table(rows: list[dict]) -> str:
    lines = [
        "| check | quantity | measured | reference | rel. error | tolerance | |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| `{r['name']}` | {markdown_cell(r['quantity'])} | {r['measured']:.6g} {r['unit']} | "
            f"{r['reference']:.6g} | {r['rel_error']:.1e} | {r['tolerance']:.0e} | "
            f"{'pass' if r['passed'] else '**FAIL**'} |"
        )
    return "\n".join(lines)


def bench_table(rows: list[dict]) -> str:
    lines = [
        "| case | nodes | method, h | wall [s] | per orbit (web: per spin) [s] | steps | "
        "real-time factor | x scipy | RK44 vs floor [us/step]; wall vs floor | target | "
        "2 cores |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        target = (
            ""
            if r["target_wall_s"] is None
            else (f"<= {r['target_wall_s']:g} s: {'met' if r['within_target'] else '**missed**'}")
        )
        per_spin = r.get("wall_per_spin_s")
        per = f"{r['wall_per_orbit_s']:.4f}" if per_spin is None else f"{per_spin:.1f} per spin"
        if r.get("wall_per_spin_after_startup_s") is not None:
            per += f" ({r['wall_per_spin_after_startup_s']:.2g} after start-up)"
        ratio = r.get("step_ratio_vs_floor")
        floor = (
            "n/a"
            if ratio is None
            else f"{r['rk44_us_per_step']:.0f} / {r['floor_us_per_step']:.1f} = {ratio:.1f}x"
        )
        if r.get("ratio_vs_floor") is not None:
            floor += f"; equal accuracy: {r['ratio_vs_floor']:.2f}x"
        cores = ""
        if r.get("speedup_2_threads") is not None:
            cores = f"2 threads: x{r['speedup_2_threads']:.2f}"
        elif r.get("speedup_2_workers") is not None:
            cores = f"2 workers: x{r['speedup_2_workers']:.2f}"
        lines.append(
            f"| `{r['name']}` | {r.get('nodes', r['n_nodes'])} | {r['method']}, "
            f"{r['step_s']:.3g} s | {r['wall_s']:.3f} | {per} | {r['steps']} | "
            f"{r['real_time_factor']:.3g} | {r['ratio_vs_scipy_analytic']:.2f} | {floor} | "
            f"{target} | {cores} |"
        )
    return "\n".join(lines)


def replace(text: str, marker: str, table: str) -> str:
    pattern = re.compile(rf"<!-- {marker} -->.*?<!-- /{marker} -->|<!-- {marker} -->", re.S)
    return pattern.sub(lambda _: f"<!-- {marker} -->\n{table}\n<!-- /{marker} -->", text, count=1)


def main() -> None:
    readme = ROOT / "README.md"
    text = readme.read_text()
    text = replace(
        text,
        "validation table",
        validation_table(json.loads((ROOT / "out/validation.json").read_text())),
    )
    text = replace(
        text, "bench table", bench_table(json.loads((ROOT / "out/bench.json").read_text()))
    )
    readme.write_text(text)


if __name__ == "__main__":
    main()
