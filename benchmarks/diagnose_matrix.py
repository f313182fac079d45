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


def confusion(cases) -> dict[str, dict[str, int]]:
    """Multi-label confusion counts over cases of (hidden causes, named causes).

    Per hidden cause h: column h when it is named; otherwise every wrongly named cause of that
    case (misattribution) or "nothing". A null case counts its named causes (or "nothing") in
    row "null case"; causes named in addition to all hidden ones go to row "(not hidden)".
    """
    conf: dict[str, dict[str, int]] = {}

    def add(r: str, c: str) -> None:
        conf.setdefault(r, {})
        conf[r][c] = conf[r].get(c, 0) + 1

    for hidden, named in cases:
        hidden, named = set(hidden), set(named)
        wrong = named - hidden
        if not hidden:
            for n in sorted(named) or ["nothing"]:
                add("null case", n)
            continue
        for h in sorted(hidden):
            if h in named:
                add(h, h)
            else:
                for n in sorted(wrong) or ["nothing"]:
                    add(h, n)
        if hidden <= named:
            for n in sorted(wrong):
                add("(not hidden)", n)
    return conf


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
        if "thermal_fade" in hidden and not doc.get("uses_disc_temperature", True):
            hidden["thermal_fade"] = {
                **hidden["thermal_fade"],
                "kappa": t0["derived"]["fade_per_energy_kJ"],
                "tau_thermal": t0["derived"]["cooling_time_s"],
            }
        rows.append((d.name, hidden, named, ratios, doc))
    conf = confusion([(hidden, named) for _, hidden, named, _, _ in rows])
    cols = [*VOCAB, "nothing"]
    print("| hidden \\ named | " + " | ".join(cols) + " |")
    print("|---" * (len(cols) + 1) + "|")
    for h in [*VOCAB, "null case", "(not hidden)"]:
        if h in conf:
            print(f"| {h} | " + " | ".join(str(conf[h].get(n, 0)) for n in cols) + " |")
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
