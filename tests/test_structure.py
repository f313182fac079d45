"""The package's structure from its sources (``benchmarks/code_structure.py``; ast, no imports)."""

from __future__ import annotations

import sys

from conftest import REPO

sys.path.insert(0, str(REPO / "benchmarks"))

import code_structure as cs  # noqa: E402


def test_no_stage_imports_a_later_stage() -> None:
    mods = cs.modules()
    order = {s: i for i, s in enumerate(cs.STAGE_ORDER)}
    edges = cs.import_edges(mods)
    assert edges, "the scan found no imports between stages"
    upward = sorted((a, b) for a, b in edges if order[a] < order[b])
    assert not upward, f"imports against the pipeline order: {upward}"


def test_every_module_names_its_public_api() -> None:
    missing = []
    for mod in cs.modules():
        names = {t.id for n in mod.tree.body if hasattr(n, "targets") for t in n.targets if hasattr(t, "id")}
        if "__all__" not in names:
            missing.append(mod.name)
    assert not missing, f"modules without __all__: {missing}"


def test_the_scan_sees_a_kernel_and_a_long_function(tmp_path) -> None:
    """The length scan skips compiled kernels and counts the rest (a scan that finds nothing
    would pass every structure check)."""
    pkg = tmp_path / "src" / "brakefiv"
    pkg.mkdir(parents=True)
    body = "\n".join(f"    x{i} = {i}" for i in range(90))
    (pkg / "m.py").write_text(
        "from numba import njit\n\n"
        f"@njit\ndef kernel():\n{body}\n    return 0\n\n"
        f"def plain():\n{body}\n    return 0\n\n"
        f"def _step():\n{body}\n    return 0\n\nstep = njit(_step)\n"
    )
    rows = cs.long_functions(cs.modules(tmp_path / "src"), limit=80)
    assert [r[1] for r in rows] == ["m.py:plain"]
