"""Summarise Snakemake ``benchmark:`` files per rule (docs/performance-cluster.md).

Reads ``<workdir>/benchmarks/<rule>/*.tsv`` (written by a build with
``BRAKEFIV_BENCHMARK=1``, workflow/rules/cluster.smk) and prints, per rule, the
number of jobs, the largest wall time ``s``, the largest ``max_rss`` (MB), the
largest ``cpu_time`` (s) and the summed wall time, as a Markdown table.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path


def read_benchmarks(workdir: Path) -> dict[str, list[dict[str, float]]]:
    """Rows of every benchmark file under workdir/benchmarks, grouped by rule (directory name)."""
    out: dict[str, list[dict[str, float]]] = {}
    for tsv in sorted((workdir / "benchmarks").glob("*/*.tsv")):
        with tsv.open() as f:
            for row in csv.DictReader(f, delimiter="\t"):
                vals = {}
                for k in ("s", "max_rss", "cpu_time", "mean_load"):
                    try:
                        vals[k] = float(row[k])
                    except (KeyError, ValueError):
                        vals[k] = float("nan")
                out.setdefault(tsv.parent.name, []).append(vals)
    return out


def summarise(rows: dict[str, list[dict[str, float]]]) -> list[dict[str, float | int | str]]:
    """Per-rule job count, max/sum wall time, max max_rss and max cpu_time."""
    table = []
    for rule, rs in sorted(rows.items()):
        table.append(
            {
                "rule": rule,
                "jobs": len(rs),
                "max_s": max(r["s"] for r in rs),
                "sum_s": sum(r["s"] for r in rs),
                "max_rss_mb": max(r["max_rss"] for r in rs),
                "max_cpu_s": max(r["cpu_time"] for r in rs),
            }
        )
    return table


def markdown(table: list[dict[str, float | int | str]]) -> str:
    lines = [
        "| rule | jobs | max s | sum s | max max_rss [MB] | max cpu_time [s] |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for t in table:
        lines.append(
            f"| `{t['rule']}` | {t['jobs']} | {t['max_s']:.2f} | {t['sum_s']:.2f} | "
            f"{t['max_rss_mb']:.0f} | {t['max_cpu_s']:.2f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("workdir", type=Path)
    p.add_argument("--json", type=Path, help="also write the table as JSON")
    args = p.parse_args(argv)
    rows = read_benchmarks(args.workdir)
    if not rows:
        print(f"no benchmark files under {args.workdir}/benchmarks", file=sys.stderr)
        return 1
    table = summarise(rows)
    print(markdown(table))
    if args.json:
        args.json.write_text(json.dumps(table, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
