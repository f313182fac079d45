"""Confusion matrix, estimates against truth and held-out gains of a hidden-effect matrix build.

Usage: ``.venv/bin/python benchmarks/diagnose_matrix.py <workdir>`` where ``<workdir>`` holds a
build of campaigns ``dm_*`` (e.g. the one of ``tests/test_diagnose_hidden.py``, or one made with
``tests/config/diagnose_matrix.yaml`` via that module's ``matrix_config``). Reads diagnosis.json
(analysis side) and the truth files (test side only) and prints Markdown for docs/diagnosis.md.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

VOCAB = [
    "viscous_friction",
    "thermal_fade",
    "friction_memory",
    "pad_stiffness_temperature",
    "disc_runout",
    "sensor_hum",
]


def _rounded(d: dict) -> dict:
    return {p: round(v, 4) if isinstance(v, float) else v for p, v in d.items()}


def main(work: Path) -> None:
    rows = []
    for d in sorted((work / "results").glob("dm_*")):
        diag = d / "diagnosis" / "diagnosis.json"
        truths = sorted((d / "truth").rglob("*.json"))
        if not diag.exists() or not truths:
            continue
        doc = json.loads(diag.read_text())
        t0 = json.loads(truths[0].read_text())
        hidden = {e["name"]: e["params"] for e in t0["effects"]}
        ratios = {}
        for f in truths:
            t = json.loads(f.read_text())
            ratios[t["ambient_temperature"]] = t["derived"].get("stiffness_ratio", 1.0)
        named = {f["cause"]: f for f in doc["findings"]}
        rows.append((d.name, hidden, named, ratios, doc))
    conf = {h: dict.fromkeys([*VOCAB, "none"], 0) for h in [*VOCAB, "none"]}
    for _, hidden, named, _, _ in rows:
        for h in hidden or ["none"]:
            for n in named or ["none"]:
                conf[h][n] += 1
    print("| hidden \\ named | " + " | ".join([*VOCAB, "none"]) + " |")
    print("|---" * (len(VOCAB) + 2) + "|")
    for h in [*VOCAB, "none"]:
        if any(conf[h].values()):
            print(f"| {h} | " + " | ".join(str(conf[h][n]) for n in [*VOCAB, "none"]) + " |")
    print()
    print("| case | hidden (truth) | named (estimate) | held-out relative reduction |")
    print("|---|---|---|---|")
    exact = 0
    for name, hidden, named, ratios, _ in rows:
        exact += set(hidden) == set(named)
        h = (
            "; ".join(
                f"{k} {json.dumps({p: round(v, 4) for p, v in v_.items() if p != 'phase'})}"
                for k, v_ in hidden.items()
            )
            or "none"
        )
        if "pad_stiffness_temperature" in hidden and len(ratios) > 1:
            h += f" (ratio {ratios[min(ratios)] / ratios[max(ratios)]:.4f})"
        n = "; ".join(f"{k} {json.dumps(_rounded(f['estimate']))}" for k, f in named.items()) or "none"
        g = "; ".join(f"{k} {f['gain']['relative_reduction']:.3f}" for k, f in named.items()) or "-"
        print(f"| {name} | {h} | {n} | {g} |")
    print()
    print(f"cases with exactly the hidden causes named: {exact} / {len(rows)}")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
