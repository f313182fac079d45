"""Measure what the code of another commit does with the plausibility cases (the *before*
column of ``docs/reliability.md``). Not a test: run by hand against a copy of the old
package, e.g.::

    git archive bf680a1 src | tar -x -C /tmp/old
    PYTHONPATH=/tmp/old/src .venv/bin/python tests/reliability_before.py         # issue 20
    git archive 738376d src | tar -x -C /tmp/old30
    PYTHONPATH=/tmp/old30/src .venv/bin/python tests/reliability_before.py 30    # issue 30

For each case it builds the campaign directory and runs the stages in process as the
workflow would: the parse-time scan (``scan_directory``), the ``rig_index`` job
(``check_campaign``), every ``preprocess_run`` and every ``preprocess_condition``. The
outcome is the first named error (``named``), an unnamed exception (``crash``) or none
(``silent``: the input went through as data).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).parent))
from reliability_cases import PLAUSIBILITY_CASES  # noqa: E402

import brakefiv  # noqa: E402
from brakefiv.errors import BrakefivError  # noqa: E402
from brakefiv.preprocess.condition import aggregate_runs  # noqa: E402
from brakefiv.preprocess.run import preprocess_run  # noqa: E402
from brakefiv.preprocess.settings import Settings  # noqa: E402
from brakefiv.rig import format as rf  # noqa: E402


def outcome(root: Path, settings: Settings) -> str:
    stage = "parse"
    try:
        rf.scan_directory(root)
        stage = "rig_index"
        index = rf.check_campaign(root)
        for cond in index["conditions"]:
            stage = "preprocess_run"
            runs = [preprocess_run(rf.read_rig(r["path"]), settings, r["path"]) for r in cond["runs"]]
            stage = "preprocess_condition"
            aggregate_runs(runs, [r["path"] for r in cond["runs"]], "c")
        n = [
            (c["ambient_temperature"], c["test_mode"], c["nominal_speed"], len(c["runs"]))
            for c in index["conditions"]
        ]
        return f"silent: accepted as {n}"
    except BrakefivError as exc:
        return f"named at {stage}: {type(exc).__name__}: {str(exc).replace(str(root), '<campaign>')[:160]}"
    except Exception as exc:  # noqa: BLE001
        return f"crash at {stage}: {type(exc).__name__}: {exc}"


def main() -> None:
    cfg = yaml.safe_load((Path(__file__).parent / "config" / "test.yaml").read_text())
    settings = Settings.from_config(cfg["preprocess"])
    print(f"# package: {brakefiv.__file__}")
    with tempfile.TemporaryDirectory() as tmp:
        issue = int(sys.argv[1]) if len(sys.argv) > 1 else 20
        for case in (c for c in PLAUSIBILITY_CASES if c.issue == issue):
            root = Path(tmp) / case.name
            case.make(root)
            print(f"{case.name}: {outcome(root, settings)}")


if __name__ == "__main__":
    main()
